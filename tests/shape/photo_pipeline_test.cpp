#include "shape/photo_pipeline.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

namespace shape {
namespace {

TEST(PhotoPipeline, EverySettingIsSetByItsKey) {
  PhotoSettings s;
  set_photo_setting(s, "segment.min_area_px", "800");
  set_photo_setting(s, "segment.packed.min_area_px", "55");
  set_photo_setting(s, "segment.split_touching", "false");
  set_photo_setting(s, "segment.threshold", "adaptive");
  set_photo_setting(s, "bed", "packed");
  EXPECT_EQ(s.segment.min_area_px, 800);
  EXPECT_EQ(s.packed.min_area_px, 55);
  EXPECT_FALSE(s.segment.split_touching);
  EXPECT_EQ(s.segment.threshold, ThresholdMethod::kAdaptive);
  EXPECT_EQ(s.bed, BedKind::kPacked);
  // Every key takes a value of its kind (all numeric/boolean keys accept "1").
  for (const std::string& k : photo_setting_keys()) {
    PhotoSettings t;
    if (k == "bed" || k == "segment.threshold" || k == "segment.colour_space" ||
        k == "segment.packed.model_file")
      continue;
    EXPECT_NO_THROW(set_photo_setting(t, k, "1")) << k;
  }
  EXPECT_GE(photo_setting_keys().size(), 25u);
  try {
    set_photo_setting(s, "segment.min_aera_px", "1");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("segment.min_area_px"), std::string::npos);
  }
  EXPECT_THROW(set_photo_setting(s, "segment.min_area_px", "lots"), std::invalid_argument);
  EXPECT_THROW(set_photo_setting(s, "segment.opening_radius_px", "1.5"), std::invalid_argument);
  EXPECT_THROW(set_photo_setting(s, "segment.packed.model_file", "/no/such/model"),
               std::invalid_argument);
}

TEST(PhotoPipeline, UnusedKeysAreRefused) {
  PhotoSettings s;
  s.bed = BedKind::kSeparate;
  EXPECT_THROW(check_settings_used(s, {"segment.packed.min_area_px"}, false),
               std::invalid_argument);
  EXPECT_NO_THROW(check_settings_used(s, {"segment.min_area_px"}, false));
  s.bed = BedKind::kPacked;
  EXPECT_THROW(check_settings_used(s, {"segment.min_area_px"}, false), std::invalid_argument);
  EXPECT_NO_THROW(check_settings_used(s, {"segment.min_area_px"}, true));  // side views
  s.bed = BedKind::kAuto;
  EXPECT_NO_THROW(check_settings_used(s, {"segment.min_area_px", "segment.packed.grow_px"}, false));
}

// A packed tile goes through the whole chain: auto detects the bed, the label image holds
// exactly the listed ids.
TEST(PhotoPipeline, PackedTileEndToEnd) {
  PhotoInput in;
  in.photo = std::filesystem::path(GANGUE_SOURCE_DIR) / "samples" / "shape" / "packed_bed" /
             "7_P1060359_3.jpg";
  PhotoSettings st;
  st.mm_per_px = 0.39;
  const PhotoResult r = process_photo(in, st);
  EXPECT_EQ(r.bed.kind, BedKind::kPacked) << r.bed.reason;
  EXPECT_TRUE(r.bed.automatic);
  EXPECT_EQ(r.scale_source, ScaleSource::kGiven);
  EXPECT_GT(r.particles.size(), 40u);
  std::set<int> ids, in_labels;
  for (const auto& p : r.particles) ids.insert(p.id);
  for (int l : r.labels.labels)
    if (l) in_labels.insert(l);
  EXPECT_EQ(ids, in_labels);
  EXPECT_EQ(r.overlay.width, 512);
}

}  // namespace
}  // namespace shape
