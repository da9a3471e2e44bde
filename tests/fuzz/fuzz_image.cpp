// libFuzzer target: arbitrary bytes as a photograph or a label image (PNG, JPEG, TIFF, BMP,
// PGM... whatever OpenCV decodes). read_image and read_label_image take a path, so each input
// is written to one temporary file. Small decoded images are also segmented (or their labels
// traced) so the code that follows loading sees odd sizes and contents. Every input must be
// decoded or refused with one of our exceptions; nothing may crash, hang or leak.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "shape/image.hpp"
#include "shape/segment.hpp"

namespace {

// Segmentation runs on images up to this many pixels (a photo's worth of work per input
// would slow fuzzing to a crawl; the code paths are the same).
constexpr long kMaxPixelsToSegment = 96 * 96;

const std::filesystem::path& temp_file() {
  static const std::filesystem::path p = [] {
    const char* dir = std::getenv("TMPDIR");
    std::string templ = std::string(dir && *dir ? dir : "/tmp") + "/gangue_fuzz_image_XXXXXX";
    const int fd = ::mkstemp(templ.data());
    if (fd < 0) std::abort();
    ::close(fd);
    return std::filesystem::path(templ);
  }();
  return p;
}

struct RemoveAtExit {
  ~RemoveAtExit() {
    std::error_code ec;
    std::filesystem::remove(temp_file(), ec);
  }
} remove_at_exit;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::filesystem::path& file = temp_file();
  {
    std::FILE* f = std::fopen(file.c_str(), "wb");
    if (!f) std::abort();
    if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
    std::fclose(f);
  }
  try {
    const shape::Image img = shape::read_image(file);
    if (static_cast<long>(img.width) * img.height <= kMaxPixelsToSegment) (void)shape::segment(img);
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  try {
    const shape::LabelImage labels = shape::read_label_image(file);
    if (static_cast<long>(labels.width) * labels.height <= kMaxPixelsToSegment) {
      (void)shape::particles_from_labels(labels, shape::OutlineMethod::kSubpixel);
      (void)shape::particles_from_labels(labels, shape::OutlineMethod::kPixelCentres);
    }
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
