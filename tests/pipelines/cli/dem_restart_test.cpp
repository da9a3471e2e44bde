// gangue dem continues from a saved state with its contact history (issue 14 part 3): a
// scenario run for 2N steps ends bitwise where a run of N steps followed by a second run of N
// steps from the first one's state.bin ends; a state that is missing, foreign, truncated or of
// other counts is refused with exit code 2, naming the file and what is wrong.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "pipelines/common/dem_state.hpp"
#include "tests/pipelines/subprocess_util.hpp"
#include "tests/pipelines/test_util.hpp"

namespace {

namespace fs = std::filesystem;
using test_subprocess::slurp;

// 300 spheres, and 4 spinning two-sphere clumps thrown faster after them, down onto a floor inside
// a drum, under a servo platen: floor, drum and pair contacts (with tangential springs), rotating
// bodies and a wall that sets its own speed. dt is explicit, so 25 ms are 1250 steps exactly.
const char* kPairTemplate = R"({"format": "gangue-clump-template", "version": 1, "name": "pair",
  "length_unit": "mm",
  "spheres": [{"center": [-1.0, 0.0, 0.0], "radius": 2.0}, {"center": [1.0, 0.0, 0.0], "radius": 2.0}]})";

std::string clumps() {
  std::string s;
  for (int k = 0; k < 4; ++k)
    s += "[[clumps]]\ntemplate = \"pair\"\nmaterial = \"gangue\"\nposition = [" +
         std::to_string(-0.012 + 0.008 * k) + ", 0.0, 0.056]\nrotation = [0.0, 0.3, " +
         std::to_string(0.5 * k) + "]\nvelocity = [0.0, 0.0, -1.5]\nangular_velocity = [" +
         std::to_string(20 - 10 * k) + ", 30.0, 5.0]\n";
  return s;
}

std::string scenario(long count, const std::string& duration, const std::string& start) {
  return R"(
[simulation]
duration = ")" +
         duration +
         R"("
dt = "2e-5 s"
output_interval = "5 ms"
write_contacts = false

[output]
vtk = false

[materials.gangue]
density = "2700 kg/m^3"
youngs_modulus = "10 MPa"
poisson_ratio = 0.25

[[interactions]]
materials = ["gangue", "gangue"]
restitution = 0.5
static_friction = 0.5
rolling_friction = 0.05

[walls.floor]
type = "plane"
material = "gangue"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[walls.drum]
type = "cylinder"
material = "gangue"
radius = "21 mm"

[walls.platen]
type = "plane"
material = "gangue"
point = [0.0, 0.0, 0.062]
normal = [0.0, 0.0, -1.0]
servo_force = "0.5 N"
servo_max_speed = "0.2 m/s"

[[fill]]
count = )" +
         std::to_string(count) +
         R"(
radius_min = "1.5 mm"
radius_max = "2.5 mm"
material = "gangue"
region_radius = "20 mm"
z_min = "0 mm"
z_max = "50 mm"
velocity = [0.3, 0.0, -0.5]

[templates.pair]
file = "pair.json"
)" + clumps() +
         start;
}

struct DemRun {
  fs::path out;
  int code = -1;
  std::string log;
};

fs::path test_dir() {
  static const fs::path d = [] {
    const fs::path p =
        fs::temp_directory_path() / ("gangue_dem_restart_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

/// Removes the runs' folder once every test is done.
struct RemoveTestDir : ::testing::Environment {
  void TearDown() override { fs::remove_all(test_dir()); }
};
[[maybe_unused]] const auto* const kRemoveTestDir =
    ::testing::AddGlobalTestEnvironment(new RemoveTestDir);

DemRun run_dem(const std::string& name, const std::string& toml,
               const std::vector<std::string>& extra = {}) {
  const fs::path dir = test_dir() / name;
  test_util::write_file(dir, "s.toml", toml);
  test_util::write_file(dir, "pair.json", kPairTemplate);
  DemRun r;
  r.out = dir / "out";
  std::vector<std::string> args = {
      "dem", (dir / "s.toml").string(), "--out", r.out.string(), "--force", "-q", "--threads", "1"};
  args.insert(args.end(), extra.begin(), extra.end());
  const test_util::GangueRun g = test_util::run_gangue(args, dir / "log.txt");
  r.code = g.code;
  r.log = g.output;
  return r;
}

/// The first run of N steps, shared by the tests (its state.bin is their input).
const DemRun& first_half() {
  static const DemRun r = run_dem("half", scenario(300, "25 ms", ""));
  return r;
}

/// The non-zero tangential springs by contact key (pair: i, j; wall: sphere, -1 - wall). The
/// lists also hold candidates without a spring, which depend on when the list was rebuilt.
std::map<std::pair<int, int>, std::string> springs(const dem::System::RawState& s) {
  std::map<std::pair<int, int>, std::string> m;
  auto add = [&](int a, int b, const dem::Vec3& v) {
    if (dem::norm(v) > 0) m[{a, b}] = std::string(reinterpret_cast<const char*>(&v), sizeof v);
  };
  for (std::size_t k = 0; k < s.pair_i.size(); ++k) add(s.pair_i[k], s.pair_j[k], s.pair_spring[k]);
  for (std::size_t k = 0; k < s.wall_sphere.size(); ++k)
    add(s.wall_sphere[k], -1 - s.wall_index[k], s.wall_spring[k]);
  return m;
}

template <class T>
bool same_bytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(DemRestart, TwoHalvesFromTheStateFileEqualOneContinuousRunBitwise) {
  const DemRun& half = first_half();
  ASSERT_EQ(half.code, 0) << half.log;
  const pipelines::DemStateFile mid = pipelines::read_dem_state(half.out / "state.bin");
  EXPECT_EQ(mid.state.step, 1250);
  EXPECT_EQ(mid.n_bodies, 304u);
  EXPECT_EQ(mid.n_spheres, 308u);
  // The split falls among loaded contacts, so the springs carried over matter.
  ASSERT_GT(mid.state.pair_spring.size(), 20u);
  ASSERT_GT(mid.state.wall_spring.size(), 5u);
  int loaded = 0;
  for (const dem::Vec3& s : mid.state.pair_spring) loaded += dem::norm(s) > 0;
  EXPECT_GT(loaded, 10);
  // The clumps (spheres 300 to 307) are among them.
  bool clump_contact = false;
  for (const auto& [key, spring] : springs(mid.state))
    clump_contact = clump_contact || key.first >= 300 || key.second >= 300;
  EXPECT_TRUE(clump_contact);

  const DemRun whole = run_dem("whole", scenario(300, "50 ms", ""));
  ASSERT_EQ(whole.code, 0) << whole.log;
  const DemRun second =
      run_dem("second", scenario(300, "25 ms", "[start]\nstate = \"../half/out/state.bin\"\n"));
  ASSERT_EQ(second.code, 0) << second.log;
  EXPECT_NE(slurp(second.out / "summary.json").find("\"start_step\": 1250"), std::string::npos);

  const pipelines::DemStateFile a = pipelines::read_dem_state(whole.out / "state.bin");
  const pipelines::DemStateFile b = pipelines::read_dem_state(second.out / "state.bin");
  EXPECT_EQ(a.state.step, 2500);
  EXPECT_EQ(b.state.step, a.state.step);
  EXPECT_EQ(std::memcmp(&a.state.time, &b.state.time, sizeof(double)), 0);
  EXPECT_TRUE(same_bytes(a.state.pos, b.state.pos));
  EXPECT_TRUE(same_bytes(a.state.vel, b.state.vel));
  EXPECT_TRUE(same_bytes(a.state.omega, b.state.omega));
  EXPECT_TRUE(same_bytes(a.state.angmom, b.state.angmom));
  EXPECT_TRUE(same_bytes(a.state.quat, b.state.quat));
  EXPECT_TRUE(same_bytes(a.state.force, b.state.force));
  EXPECT_TRUE(same_bytes(a.state.wall_points, b.state.wall_points));
  EXPECT_TRUE(same_bytes(a.state.wall_velocities, b.state.wall_velocities));
  const auto springs_a = springs(a.state);
  EXPECT_GT(springs_a.size(), 20u);
  EXPECT_TRUE(springs_a == springs(b.state));
  // The body rows of the two CSV histories end on the same last row.
  const std::string csv_a = slurp(whole.out / "bodies.csv"),
                    csv_b = slurp(second.out / "bodies.csv");
  ASSERT_GT(csv_a.size(), 300u * 20);
  EXPECT_EQ(csv_a.substr(csv_a.size() - csv_a.size() / 20),
            csv_b.substr(csv_b.size() - csv_a.size() / 20));
}

/// Runs the second half from `state` (written into its folder first when not empty).
DemRun start_from(const std::string& name, const std::string& bytes, long count = 300,
                  const std::vector<std::string>& extra = {}) {
  const fs::path dir = test_dir() / name;
  fs::create_directories(dir);
  if (!bytes.empty()) std::ofstream(dir / "given.bin", std::ios::binary) << bytes;
  return run_dem(name, scenario(count, "1 ms", "[start]\nstate = \"given.bin\"\n"), extra);
}

void expect_refused(const DemRun& r, const std::string& what) {
  EXPECT_EQ(r.code, 2) << r.log;
  EXPECT_NE(r.log.find("given.bin"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("start.state"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find(what), std::string::npos) << r.log;
  EXPECT_FALSE(fs::exists(r.out / "state.bin")) << "nothing is written for a refused start";
}

TEST(DemRestart, RefusesAMissingStateFile) {
  expect_refused(start_from("missing", ""), "no such file");
}

TEST(DemRestart, RefusesAFileThatIsNotAStateFile) {
  expect_refused(start_from("magic", std::string("time,x,y,z\n0,1,2,3\n") + std::string(64, '0')),
                 "not a gangue dem state file");
}

TEST(DemRestart, RefusesATruncatedStateFile) {
  ASSERT_EQ(first_half().code, 0) << first_half().log;
  const std::string bytes = slurp(first_half().out / "state.bin");
  expect_refused(start_from("truncated", bytes.substr(0, bytes.size() - 100)), "truncated");
}

TEST(DemRestart, RefusesAStateOfOtherCounts) {
  ASSERT_EQ(first_half().code, 0) << first_half().log;
  const DemRun r = start_from("counts", slurp(first_half().out / "state.bin"), 299);
  expect_refused(r, "the state holds 304 bodies, 308 spheres and 3 walls");
  EXPECT_NE(r.log.find("the scenario builds 303 bodies, 307 spheres"), std::string::npos) << r.log;
}

TEST(DemRestart, RefusesAStateOfOtherSpheres) {
  ASSERT_EQ(first_half().code, 0) << first_half().log;
  // The same counts, but a fill of another seed: other radii.
  const DemRun r = start_from("radii", slurp(first_half().out / "state.bin"), 300, {"--seed", "8"});
  expect_refused(r, "in the state,");
  EXPECT_NE(r.log.find("--seed"), std::string::npos) << r.log;
}

}  // namespace
