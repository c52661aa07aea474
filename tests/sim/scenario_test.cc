// Scenario files: the shipped scenarios load; overrides reach any key, including list
// elements; bad files fail with a ConfigError naming the key.
#include "etde/sim/scenario.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "etde/io/errors.h"
#include "etde/sim/simulator.h"

namespace etde::sim {
namespace {

namespace fs = std::filesystem;

const fs::path kScenarios = fs::path(ETDE_SOURCE_DIR) / "config/scenarios";

fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path path = fs::temp_directory_path() / ("etde_sim_scenario_test_" + name + ".yaml");
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const fs::path& file, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenario(file, overrides);
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, PrototypeMatchesThePaper) {
  const Scenario s = LoadScenario(kScenarios / "prototype.yaml");
  ASSERT_EQ(s.segments.size(), 5u);
  EXPECT_EQ(s.segments[0].kind, SegmentKind::kStraight);
  EXPECT_DOUBLE_EQ(s.segments[0].length_m, 6.0);
  EXPECT_EQ(s.segments[1].kind, SegmentKind::kElbow);
  EXPECT_DOUBLE_EQ(s.segments[1].bend_radius_m, 0.762);
  EXPECT_NEAR(s.segments[1].CentrelineLength(), 1.196, 1e-3);  // §6.1
  EXPECT_EQ(s.segments[3].kind, SegmentKind::kTee);
  EXPECT_DOUBLE_EQ(s.segments[3].branch_radius_m, 0.2421);
  EXPECT_NEAR(s.pipe.MeanRadius(), 0.2421, 1e-12);
  EXPECT_DOUBLE_EQ(s.trajectory.speed_m_s, 0.5);
  EXPECT_DOUBLE_EQ(s.camera.rate_hz, 10.0);
}

TEST(Scenario, EveryShippedScenarioLoadsAndBuilds) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kScenarios)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = LoadScenario(entry.path());
    CameraParams small = s.camera;
    small.width = 8;
    small.height = 6;
    const Simulator sim(s, small, 1);
    EXPECT_GT(sim.run_length_m(), 1.0);
    ++count;
  }
  EXPECT_GE(count, 10);
}

TEST(Scenario, OverridesReachAnyKey) {
  const std::vector<std::string> sets = {"trajectory.roll_deg=180",
                                         "segments.1.direction_deg=-90",
                                         "segments.1.bend_angle_deg=45",
                                         "physics.multipath.enabled=true",
                                         "physics.depth_noise.scale=3",
                                         "camera.width=320",
                                         "pipe.d_max_m=0.49"};
  const Scenario s = LoadScenario(kScenarios / "prototype.yaml", sets);
  EXPECT_NEAR(s.trajectory.roll, DegToRad(180), 1e-12);
  EXPECT_NEAR(s.segments[1].direction, DegToRad(-90), 1e-12);
  EXPECT_NEAR(s.segments[1].bend_angle, DegToRad(45), 1e-12);
  EXPECT_TRUE(s.physics.multipath);
  EXPECT_DOUBLE_EQ(s.physics.depth_noise_scale, 3.0);
  EXPECT_EQ(s.camera.width, 320);
  EXPECT_DOUBLE_EQ(s.pipe.d_max_m, 0.49);
}

TEST(Scenario, BadOverridesAreConfigErrors) {
  const fs::path file = kScenarios / "prototype.yaml";
  EXPECT_NE(LoadError(file, {"trajectory.rol_deg=3"}).find("trajectory.rol_deg"),
            std::string::npos);
  EXPECT_NE(LoadError(file, {"segments.9.length_m=3"}).find("beyond the list"), std::string::npos);
  EXPECT_NE(LoadError(file, {"no_equals_sign"}).find("KEY=VALUE"), std::string::npos);
  EXPECT_NE(LoadError(file, {"trajectory.speed_m_s=60"}).find("out of range"), std::string::npos);
  EXPECT_NE(LoadError(file, {"segments.0.bend_radius_m=1"}).find("segments[0].bend_radius_m"),
            std::string::npos);  // a straight has no bend radius
}

TEST(Scenario, FileErrorsNameTheKeyAndLine) {
  const fs::path unknown = WriteTemp("unknown", R"(segments:
  - {type: straight, length_m: 3}
physics:
  depth_noise: {enabled: true, sigma: 3}
)");
  const std::string e1 = LoadError(unknown);
  EXPECT_NE(e1.find("physics.depth_noise.sigma"), std::string::npos) << e1;
  EXPECT_NE(e1.find(":4:"), std::string::npos) << e1;

  const fs::path no_type = WriteTemp("no_type", "segments:\n  - {length_m: 3}\n");
  EXPECT_NE(LoadError(no_type).find("segments[0].type"), std::string::npos);

  const fs::path bad_kind = WriteTemp("bad_kind", "segments:\n  - {type: bend}\n");
  EXPECT_NE(LoadError(bad_kind).find("not one of"), std::string::npos);

  const fs::path no_segments = WriteTemp("no_segments", "pipe: {d_max_m: 0.5, d_min_m: 0.5}\n");
  EXPECT_NE(LoadError(no_segments).find("segments"), std::string::npos);

  const fs::path wide_branch = WriteTemp("wide_branch", R"(segments:
  - {type: straight, length_m: 3}
  - {type: tee, branch_radius_m: 0.3}
)");
  EXPECT_NE(LoadError(wide_branch).find("segments[1].branch_radius_m"), std::string::npos);

  const fs::path off_axis = WriteTemp("off_axis", R"(segments:
  - {type: straight, length_m: 3}
trajectory: {dy_offset_m: 0.2, dy_amplitude_m: 0.05}
)");
  EXPECT_NE(LoadError(off_axis).find("trajectory"), std::string::npos);

  const fs::path tight_bend = WriteTemp("tight_bend", R"(segments:
  - {type: elbow, bend_radius_m: 0.2, bend_angle_deg: 90}
)");
  EXPECT_NE(LoadError(tight_bend).find("segments[0].bend_radius_m"), std::string::npos);

  EXPECT_NE(LoadError(kScenarios / "does_not_exist.yaml").find("cannot open"), std::string::npos);
}

TEST(Scenario, ShaftTeeDefaultsToAShortStub) {
  const fs::path shaft = WriteTemp("shaft", R"(segments:
  - {type: straight, length_m: 3}
  - {type: tee, tee_type: shaft, branch_radius_m: 0.1}
)");
  const Scenario s = LoadScenario(shaft);
  EXPECT_EQ(s.segments[1].tee_type, TeeType::kShaft);
  EXPECT_DOUBLE_EQ(s.segments[1].branch_length_m, 0.3);
}

TEST(Scenario, InconsistentScenarioInCodeIsRejectedBySimulator) {
  Scenario s;
  EXPECT_THROW(Simulator(s, CameraParams{}, 1), std::invalid_argument);  // no segments
  s.segments = {Segment::Straight(2.0)};
  CameraParams bad;
  bad.max_range_m = 0.05;
  EXPECT_THROW(Simulator(s, bad, 1), std::invalid_argument);
}

}  // namespace
}  // namespace etde::sim
