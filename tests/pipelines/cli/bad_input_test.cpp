// Bad input is refused with a message that names the file, the key and the value and says
// what is expected, before any output is written (issue 7, item 4). Most checks drive the
// `gangue` binary (GANGUE_BIN) on tiny inputs in a temporary folder, as a user would.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clump/mesh_io.hpp"
#include "core/shape_library.hpp"
#include "pipelines/common/config.hpp"
#include "pipelines/compress/compress_spec.hpp"
#include "shape/image.hpp"
#include "tests/pipelines/test_util.hpp"

namespace pipelines {
namespace {

namespace fs = std::filesystem;

// A compression test small enough to run in seconds: ~20 ellipsoids of 5-8 mm in a 30 mm
// drum, loaded to a tiny strain. Same materials as samples/compress/ci.toml.
const std::string kTinyCompress = R"(
[sample]
mass = "0.01 kg"
[grading]
n = 0.5
d_max = "8 mm"
sieves = ["4 mm", "8 mm"]
cutoff = "5 mm"
[shapes]
ratio = [1, 0, 0, 0, 0]
[drum]
diameter = "30 mm"
height = "40 mm"
[deposition]
settle_speed = "20 mm/s"
max_time = "1 s"
[compression]
rate = "0.2 m/s"
target_stress = "5 GPa"
max_strain = 0.01
record_strain = 0.001
snapshot_strain = 0.005
[output]
plots = false
vtk = false
)" + test_util::kGangueMaterial + R"(
[materials.steel]
density = "7850 kg/m^3"
youngs_modulus = "193 GPa"
poisson_ratio = 0.28
[[interactions]]
materials = ["gangue", "gangue"]
restitution = 0.16
static_friction = 0.44
rolling_friction = 0.05
[[interactions]]
materials = ["gangue", "steel"]
restitution = 0.23
static_friction = 0.27
rolling_friction = 0.05
)";

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test_util::make_temp_dir("gangue_bad_input_"); }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path write(const std::string& name, const std::string& content) const {
    return test_util::write_file(dir_, name, content);
  }

  using Result = test_util::GangueRun;

  /// Runs `gangue ARGS` and collects its output.
  Result gangue(const std::vector<std::string>& args) const {
    return test_util::run_gangue(args, dir_ / "gangue.log");
  }

  /// Expects a refusal (non-zero exit) whose message holds every one of `parts`, and no
  /// results folder `out`.
  void expect_refused(const Result& r, const std::vector<std::string>& parts,
                      const fs::path& out) const {
    EXPECT_NE(r.code, 0) << r.output;
    for (const std::string& p : parts)
      EXPECT_NE(r.output.find(p), std::string::npos) << "'" << p << "' not in: " << r.output;
    EXPECT_FALSE(fs::exists(out)) << out << " was created: " << r.output;
  }

  Result compress(const std::vector<std::string>& sets, const std::string& text = kTinyCompress) {
    const fs::path cfg = write("tiny.toml", text);
    std::vector<std::string> args = {"compress", cfg.string(), "--out", out().string(), "-q"};
    for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
    return gangue(args);
  }

  fs::path out() const { return dir_ / "out"; }
  fs::path dir_;
};

// --- configuration keys and units -------------------------------------------------------

TEST_F(BadInput, UnknownConfigKeyNamesFileKeyAndValue) {
  const Result r = compress({}, std::string(kTinyCompress) + "[simulation]\nfrcition = 0.3\n");
  expect_refused(r, {"tiny.toml", "simulation.frcition", "0.3", "unknown key", "misspelt"}, out());
}

TEST_F(BadInput, UnitOfTheWrongKindNamesOverrideKeyValueAndTheExpectedKind) {
  const Result r = compress({"drum.diameter=\"30 kg\""});
  expect_refused(r, {"--set '", "drum.diameter", "30 kg", "a mass", "expected a length", "mm"},
                 out());
}

TEST_F(BadInput, UnknownUnitAndMissingNumberAreRefused) {
  expect_refused(compress({"compression.rate=\"0.2 furlongs\""}),
                 {"--set '", "compression.rate", "0.2 furlongs", "unknown unit", "a velocity"},
                 out());
  expect_refused(compress({"drum.height=\"tall\""}),
                 {"--set '", "drum.height", "tall", "not a number", "a length"}, out());
  expect_refused(compress({"sample.mass=true"}),
                 {"--set '", "sample.mass", "true", "expected a mass"}, out());
}

TEST_F(BadInput, MissingRequiredKeyIsNamedWithTheFile) {
  write("photos/a.png", "x");
  const fs::path project = write("project.toml", "[shape]\nphotos = [\"photos\"]\n");
  const Result r = gangue({"run", project.string(), "--out", out().string()});
  expect_refused(r, {"project.toml", "missing key 'compress.config'", "a string"}, out());
  // And at the library level: a missing number says which kind of quantity it wants.
  const Config c = Config::parse("[drum]\n", "lib.toml");
  try {
    c.number("drum.diameter", Unit::kLength);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("lib.toml: missing key 'drum.diameter' (a length)"),
              std::string::npos)
        << e.what();
  }
}

// --- photographs --------------------------------------------------------------------------

TEST_F(BadInput, EmptyPhotoFolderIsRefusedAndNothingIsWritten) {
  fs::create_directories(dir_ / "empty");
  write("empty/notes.txt", "no photos here");
  const Result r = gangue({"shape", (dir_ / "empty").string(), "--out", out().string(), "-q"});
  expect_refused(r, {"empty", "holds no image files", "expected image files"}, out());
}

TEST_F(BadInput, EmptyPhotoListOfAProjectIsRefused) {
  const fs::path cfg = write("tiny.toml", kTinyCompress);
  const fs::path project = write(
      "project.toml", "[shape]\nphotos = []\n[compress]\nconfig = \"" + cfg.string() + "\"\n");
  const Result r = gangue({"run", project.string(), "--out", out().string()});
  expect_refused(r, {"project.toml", "shape.photos", "[]", "at least one photo"}, out());
}

TEST_F(BadInput, ABadCompressionValueStopsGangueRunBeforeTheShapeStage) {
  write("photos/a.png", "x");
  const fs::path cfg = write("tiny.toml", kTinyCompress);
  const fs::path project =
      write("project.toml",
            "[shape]\nphotos = [\"photos\"]\n[compress]\nconfig = \"" + cfg.string() + "\"\n");
  const Result r = gangue({"run", project.string(), "--out", out().string(), "--set",
                           "compress.compression.max_strain=1.5"});
  expect_refused(
      r, {"--set 'compression.max_strain=1.5'", "compression.max_strain", "1.5", "(0, 1)"}, out());
  EXPECT_EQ(r.output.find("[shape]"), std::string::npos) << "no stage ran:\n" << r.output;
}

TEST_F(BadInput, AClumpAccuracyOutsideZeroToOneIsRefusedBeforeAnyStage) {
  write("photos/a.png", "x");
  const fs::path cfg = write("tiny.toml", kTinyCompress);
  const fs::path project = write("project.toml",
                                 "[shape]\nphotos = [\"photos\"]\n[clump]\n"
                                 "accuracy = 1.5\n[compress]\nconfig = \"" +
                                     cfg.string() + "\"\n");
  const Result r = gangue({"run", project.string(), "--out", out().string()});
  expect_refused(r, {"project.toml", "clump.accuracy", "1.5", "(0, 1)"}, out());
  EXPECT_EQ(r.output.find("[shape]"), std::string::npos) << "no stage ran:\n" << r.output;
}

TEST_F(BadInput, CorruptImageIsRefusedNamingTheFileAndNothingIsWritten) {
  const fs::path bad = write("pebble.png", "\x89PNG\r\n\x1a\n but then nothing an image holds");
  const Result r = gangue({"shape", bad.string(), "--out", out().string(), "-q"});
  expect_refused(r, {"pebble.png", "not an image", "PNG, JPEG", "nothing written"}, out());
}

TEST_F(BadInput, TruncatedPngIsAnInvalidArgumentNamingTheFile) {
  shape::Image img;
  img.width = 32, img.height = 32, img.channels = 3;
  img.data.assign(32 * 32 * 3, 0);
  for (std::size_t i = 0; i < img.data.size(); ++i) img.data[i] = static_cast<std::uint8_t>(i * 7);
  const std::vector<std::uint8_t> png = shape::encode_png(img);
  const fs::path cut =
      write("cut.png", std::string(reinterpret_cast<const char*>(png.data()), png.size() / 2));
  try {
    shape::read_image(cut);
    FAIL() << "a truncated PNG was decoded";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cut.png"), std::string::npos) << e.what();
  }
}

// --- meshes -------------------------------------------------------------------------------

TEST_F(BadInput, OpenMeshIsRefusedNamingTheFileAndTheDefect) {
  // A tetrahedron with one face missing.
  const fs::path open = write("open.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                              "f 1 3 2\nf 1 2 4\nf 1 4 3\n");
  const Result r = gangue({"clump", "--mesh", open.string(), "--out", out().string(), "-q"});
  expect_refused(r, {"open.obj", "not a closed solid surface", "border edges", "--repair"}, out());
}

TEST_F(BadInput, EmptyMeshIsRefusedNamingTheFile) {
  const fs::path empty = write("empty.obj", "# only vertices\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  const Result r = gangue({"clump", "--mesh", empty.string(), "--out", out().string(), "-q"});
  expect_refused(r, {"empty.obj", "empty mesh (no triangles)"}, out());
}

TEST_F(BadInput, TruncatedOrLyingMeshFilesAreRefusedBeforeAssimpTrustsThem) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const fs::path ply = write("huge.ply", header + "0 0 0\n1 0 0\n");
  try {
    clump::read_mesh(ply);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("huge.ply"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  const fs::path off = write("lying.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 9\n");
  try {
    clump::read_mesh(off);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lying.off"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vertex index 9"), std::string::npos) << e.what();
  }
  const fs::path nan = write("nan.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\n"
                             "property double y\nproperty double z\nelement face 1\n"
                             "property list uchar int vertex_indices\nend_header\n"
                             "nan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  try {
    clump::read_mesh(nan);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nan.ply: vertex 0"), std::string::npos) << e.what();
  }
}

// --- grading ------------------------------------------------------------------------------

TEST_F(BadInput, GradingExponentOutsideZeroOneIsRefused) {
  expect_refused(compress({"grading.n=1.5"}), {"--set '", "grading.n", "1.5", "(0, 1]"}, out());
  expect_refused(compress({"grading.n=0"}), {"--set '", "grading.n", "= 0", "(0, 1]"}, out());
  expect_refused(compress({"grading.n=-0.2"}), {"grading.n", "-0.2", "(0, 1]"}, out());
  const Result g = gangue({"grade", "--n", "1.2", "--out", out().string()});
  expect_refused(g, {"--n 1.2", "(0, 1]"}, out());
}

TEST_F(BadInput, SievesOutOfOrderAreRefused) {
  const Result r = compress({"grading.sieves=[\"8 mm\", \"4 mm\"]"});
  expect_refused(r, {"--set '", "grading.sieves", "8 mm", "out of order", "ascending"}, out());
  const Result g = gangue({"grade", "--sieves", "20,10,30,40", "--out", out().string()});
  expect_refused(g, {"--sieves '20,10,30,40'", "out of order", "ascending"}, out());
}

// --- shape ratios -------------------------------------------------------------------------

TEST_F(BadInput, NegativeOrAllZeroShapeRatiosAreRefused) {
  expect_refused(compress({"shapes.ratio=[1, -2, 0, 0, 0]"}),
                 {"--set '", "shapes.ratio", "-2", "cone", "must be >= 0"}, out());
  expect_refused(compress({"shapes.ratio=[0, 0, 0, 0, 0]"}),
                 {"--set '", "shapes.ratio", "all shape ratios are zero", "> 0"}, out());
  // The same from a shape library.
  std::string text = kTinyCompress;
  text.replace(text.find("ratio = [1, 0, 0, 0, 0]"), 23, "library = \"lib.json\"");
  core::ShapeLibrary lib;
  lib.sieve_edges_mm = {0, 10, 20};
  write("lib.json", core::library_to_json(lib));  // no particles: all ratios zero
  expect_refused(compress({}, text),
                 {"tiny.toml", "shapes.library", "lib.json", "all shape ratios are zero"}, out());
  lib.shape_ratio = {1, 0, -0.5, 0, 0};
  write("lib.json", core::library_to_json(lib));
  expect_refused(compress({}, text), {"shapes.library", "lib.json", "sheet", "-0.5", ">= 0"},
                 out());
}

// --- drum ---------------------------------------------------------------------------------

TEST_F(BadInput, DrumTooSmallForTheLargestParticleIsRefused) {
  expect_refused(compress({"drum.diameter=\"10 mm\""}),
                 {"--set '", "drum.diameter", "10 mm", "too small for the largest particle",
                  "must be below the diameter"},
                 out());
}

TEST_F(BadInput, DrumTooSmallForALongTemplateFileIsRefused) {
  // A rod of three 1 mm spheres, 6 mm long and 2 mm across: scaled to I = 8 mm it is 24 mm
  // long, so it cannot lie in a 20 mm drum even though the parametric classes would.
  write("rod.json", R"({"name": "rod", "length_unit": "mm", "spheres": [
      {"center": [-2, 0, 0], "radius": 1}, {"center": [0, 0, 0], "radius": 1},
      {"center": [2, 0, 0], "radius": 1}]})");
  expect_refused(compress({"drum.diameter=\"20 mm\"", "shapes.ellipsoid.template=\"rod.json\""}),
                 {"--set '", "drum.diameter", "too small", "24.0", "template file"}, out());
}

// --- a target stress never reached --------------------------------------------------------

TEST_F(BadInput, TargetStressNeverReachedEndsClearlyAndKeepsTheResults) {
  const Result r = compress({});
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: target stress 5e+03 MPa NOT reached"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("strain limit 0.010"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("results kept"), std::string::npos) << r.output;
  ASSERT_TRUE(fs::exists(out() / "stress_strain.csv"));
  std::ifstream in(out() / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_FALSE(s.at("loading").at("target_reached").get<bool>());
  EXPECT_NE(s.at("loading").at("stop_reason").get<std::string>().find("NOT reached"),
            std::string::npos);
  std::ifstream csv(out() / "stress_strain.csv");
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_GT(rows, 5) << "the curve up to the strain limit is kept";
}

// A deposition that cannot settle in the time allowed: the message names the config file and
// the keys to change, and no half-made results folder is left behind.
TEST_F(BadInput, DepositionThatNeverSettlesNamesTheConfigAndLeavesNoFolder) {
  const Result r =
      compress({"deposition.max_time=\"0.03 s\"", "deposition.settle_speed=\"0.1 mm/s\""});
  expect_refused(r, {"tiny.toml", "deposition.max_time", "settle_speed"}, out());
}

// --- gangue repose ------------------------------------------------------------------------

TEST_F(BadInput, ABadReposeValueIsRefusedWithExitCodeTwo) {
  const std::string ci = std::string(GANGUE_SOURCE_DIR) + "/samples/repose/ci.toml";
  Result r = gangue({"repose", ci, "--out", out().string(), "-q", "--set", "angle.sectors=5"});
  EXPECT_EQ(r.code, 2) << r.output;
  // A value from --set is blamed on the override, not on the file (docs/config.md).
  expect_refused(r, {"--set 'angle.sectors=5'", "angle.sectors", "5", "even"}, out());
  r = gangue(
      {"repose", ci, "--out", out().string(), "-q", "--set", "cylinder.lift_speed=\"-1 mm/s\""});
  EXPECT_EQ(r.code, 2) << r.output;
  expect_refused(r, {"--set 'cylinder.lift_speed=\"-1 mm/s\"'", "-1 mm/s"}, out());
}

TEST_F(BadInput, AHeapThatNeverRestsNamesRestMaxTimeAndLeavesNoFolder) {
  const std::string ci = std::string(GANGUE_SOURCE_DIR) + "/samples/repose/ci.toml";
  const Result r =
      gangue({"repose", ci, "--out", out().string(), "-q", "--set", "sample.mass=\"0.03 kg\"",
              "--set", "rest.max_time=\"0.01 s\"", "--set", "rest.min_time=0"});
  EXPECT_EQ(r.code, 1) << r.output;
  expect_refused(r, {"ci.toml", "rest.max_time", "never cleared the heap"}, out());
}

}  // namespace
}  // namespace pipelines
