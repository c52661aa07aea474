// etde-inspect's numbers against a recording whose content is set by hand: every figure has a
// closed-form expectation computed here independently of the summary code.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "etde/inspect/summary.h"
#include "etde/io/recording.h"
#include "etde/process/run_command.h"

namespace etde::inspect {
namespace {

namespace fs = std::filesystem;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// A point at range r along a fixed oblique direction (3-4-12 → |d| = 13), so |p| is not just x.
PointXYZI AtRange(float r) {
  return {r * 3.0f / 13.0f, -r * 4.0f / 13.0f, r * 12.0f / 13.0f, 1.0f};
}

struct Expected {
  double valid_mean, valid_min;
  std::uint64_t valid_min_frame;
  double range_min, range_median, range_max;
  std::size_t frames_without_valid;
  double odo_first, odo_last;
  bool monotonic;
  std::size_t decreases;
  double norm_min, norm_max;
  Eigen::Vector3d mean_dir;
  double max_dev_deg, down_deg;
  std::size_t stamped;
  double interval_s;
};

// Three 8x6 frames:
//  #10: 36 valid points at ranges 1..36 (shuffled), 12 NaN → ratio 0.75, median 18.5
//  #11: 48 valid, 47 at 2 m and one at 50 m                → ratio 1, median 2, max 50
//  #12: all NaN                                             → ratio 0, no ranges
// Odometer 1.0, 2.5, 2.0 (one decrease). Gravity (0,0,2), (0,0,1), (0,sin 10°,cos 10°).
// Stamps on the first two frames only, 0.1 s apart.
Expected MakeRecording(const fs::path& dir) {
  io::RecordingWriter writer(dir);
  Frame f;
  f.width = 8;
  f.height = 6;
  f.points.assign(48, {kNaN, kNaN, kNaN, 0.0f});
  std::vector<float> ranges;
  for (int r = 1; r <= 36; ++r) ranges.push_back(static_cast<float>(r));
  std::shuffle(ranges.begin(), ranges.end(), std::mt19937(7));
  for (std::size_t i = 0, k = 0; i < 48; ++i)
    if (i % 4 != 1) f.points[i] = AtRange(ranges[k++]);  // 12 of 48 stay NaN
  f.meta.index = 10;
  f.meta.odometer_m = 1.0;
  f.meta.gravity = Eigen::Vector3d(0, 0, 2);  // written as is: length 2 in frames.csv
  f.meta.has_stamp = true;
  f.meta.stamp_ns = 5'000'000'000;
  writer.Write(f);

  for (std::size_t i = 0; i < 48; ++i) f.points[i] = AtRange(i == 17 ? 50.0f : 2.0f);
  f.meta.index = 11;
  f.meta.odometer_m = 2.5;
  f.meta.gravity = Eigen::Vector3d(0, 0, 1);
  f.meta.stamp_ns = 5'100'000'000;
  writer.Write(f);

  const double tilt = 10.0 * kPi / 180.0;
  f.points.assign(48, {kNaN, kNaN, kNaN, 3.0f});
  f.meta.index = 12;
  f.meta.odometer_m = 2.0;
  f.meta.gravity = Eigen::Vector3d(0, std::sin(tilt), std::cos(tilt));
  f.meta.has_stamp = false;
  writer.Write(f);
  writer.Close();

  Expected e;
  e.valid_mean = (0.75 + 1.0 + 0.0) / 3.0;
  e.valid_min = 0.0;
  e.valid_min_frame = 12;
  e.range_min = 1.0;
  e.range_median = (18.5 + 2.0) / 2.0;  // median of the two frame medians
  e.range_max = 50.0;
  e.frames_without_valid = 1;
  e.odo_first = 1.0;
  e.odo_last = 2.0;
  e.monotonic = false;
  e.decreases = 1;
  e.norm_min = 1.0;
  e.norm_max = 2.0;
  // Mean of the unit directions (0,0,1), (0,0,1), (0,s,c): it lies α = atan(s / (2 + c)) from +Z;
  // the tilted frame is 10° - α from it, farther than the other two (α).
  const double alpha = std::atan(std::sin(tilt) / (2.0 + std::cos(tilt)));
  e.mean_dir = Eigen::Vector3d(0, std::sin(alpha), std::cos(alpha));
  e.max_dev_deg = 10.0 - alpha * 180.0 / kPi;
  e.down_deg = alpha * 180.0 / kPi;
  e.stamped = 2;
  e.interval_s = 0.1;
  return e;
}

class InspectTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("etde_inspect_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    expected_ = MakeRecording(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  Expected expected_;
};

constexpr double kTol = 1e-6;  // ranges are float32 (|p| of a float point)

TEST_F(InspectTest, SummaryNumbersMatchTheKnownContent) {
  io::RecordingReader reader(dir_);
  std::vector<std::size_t> progress;
  const RecordingSummary s = SummarizeRecording(reader, [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 3u);
    progress.push_back(done);
  });
  const Expected& e = expected_;
  EXPECT_EQ(progress, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.width, 8u);
  EXPECT_EQ(s.height, 6u);
  EXPECT_TRUE(s.uniform_resolution);
  EXPECT_NEAR(*s.valid_ratio_mean, e.valid_mean, 1e-12);
  EXPECT_EQ(*s.valid_ratio_min, e.valid_min);
  EXPECT_EQ(*s.valid_ratio_min_frame, e.valid_min_frame);
  EXPECT_NEAR(*s.range_min_m, e.range_min, kTol);
  EXPECT_NEAR(*s.range_median_m, e.range_median, 10 * kTol);
  EXPECT_NEAR(*s.range_max_m, e.range_max, 50 * kTol);
  EXPECT_EQ(s.frames_without_valid_points, e.frames_without_valid);
  EXPECT_EQ(*s.odometer_first_m, e.odo_first);
  EXPECT_EQ(*s.odometer_last_m, e.odo_last);
  EXPECT_EQ(s.odometer_monotonic, e.monotonic);
  EXPECT_EQ(s.odometer_decreases, e.decreases);
  EXPECT_NEAR(*s.gravity_norm_min, e.norm_min, 1e-15);
  EXPECT_NEAR(*s.gravity_norm_max, e.norm_max, 1e-15);
  EXPECT_NEAR((*s.gravity_mean_direction - e.mean_dir).norm(), 0.0, 1e-12);
  EXPECT_NEAR(*s.gravity_max_deviation_deg, e.max_dev_deg, 1e-9);
  EXPECT_NEAR(*s.gravity_angle_to_camera_down_deg, e.down_deg, 1e-9);
  EXPECT_EQ(s.frames_with_stamp, e.stamped);
  EXPECT_NEAR(*s.mean_frame_interval_s, e.interval_s, 1e-12);
}

TEST_F(InspectTest, OpticalFrameChangesOnlyTheGravityFigures) {
  // Read as optical: ranges do not depend on the frame; gravity (0,0,2)_O is (2,0,0)_C.
  io::RecordingReader reader(dir_, io::PointFrame::kOptical);
  const RecordingSummary s = SummarizeRecording(reader);
  EXPECT_NEAR(*s.range_median_m, expected_.range_median, 10 * kTol);
  // (0,0,1)_O is +X_C, (0,s,c)_O is (c,0,s)_C: the mean is α from +X_C toward +Z_C.
  EXPECT_NEAR(*s.gravity_angle_to_camera_down_deg, 90.0 - expected_.down_deg, 1e-9);
}

// 'path' for the shell. (Built with append: `"'" + std::string&&` trips GCC 12's -Wrestrict.)
std::string Quoted(const fs::path& path) {
  std::string text(1, '\'');
  text.append(path.string());
  text.push_back('\'');
  return text;
}

// Runs etde-inspect and returns its stdout and exit code.
std::pair<std::string, int> RunInspect(const std::string& args) {
  const etde::process::CommandResult r =
      etde::process::RunCommand(std::string(ETDE_INSPECT_EXE) + " " + args + " 2>/dev/null");
  return {r.out, r.exit_code};
}

TEST_F(InspectTest, ExecutablePrintsTheSameNumbersAsJson) {
  const auto [out, code] = RunInspect("--json " + Quoted(dir_));
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);  // exactly one JSON object on stdout
  const Expected& e = expected_;
  EXPECT_EQ(j["recording"], dir_.string());
  EXPECT_EQ(j["frame"], "camera");
  EXPECT_EQ(j["frames"], 3);
  EXPECT_EQ(j["resolution"]["width"], 8);
  EXPECT_EQ(j["resolution"]["height"], 6);
  EXPECT_EQ(j["resolution"]["organized"], true);
  EXPECT_EQ(j["resolution"]["uniform"], true);
  EXPECT_NEAR(j["valid_ratio"]["mean"].get<double>(), e.valid_mean, 1e-12);
  EXPECT_EQ(j["valid_ratio"]["min"].get<double>(), e.valid_min);
  EXPECT_EQ(j["valid_ratio"]["min_frame"], e.valid_min_frame);
  EXPECT_NEAR(j["range_m"]["min"].get<double>(), e.range_min, kTol);
  EXPECT_NEAR(j["range_m"]["median"].get<double>(), e.range_median, 10 * kTol);
  EXPECT_NEAR(j["range_m"]["max"].get<double>(), e.range_max, 50 * kTol);
  EXPECT_EQ(j["range_m"]["frames_without_valid_points"], e.frames_without_valid);
  EXPECT_EQ(j["odometer_m"]["first"].get<double>(), e.odo_first);
  EXPECT_EQ(j["odometer_m"]["last"].get<double>(), e.odo_last);
  EXPECT_NEAR(j["odometer_m"]["span"].get<double>(), e.odo_last - e.odo_first, 1e-15);
  EXPECT_EQ(j["odometer_m"]["monotonic"], e.monotonic);
  EXPECT_EQ(j["odometer_m"]["decreases"], e.decreases);
  EXPECT_NEAR(j["gravity"]["norm_min"].get<double>(), e.norm_min, 1e-15);
  EXPECT_NEAR(j["gravity"]["norm_max"].get<double>(), e.norm_max, 1e-15);
  ASSERT_EQ(j["gravity"]["mean_direction"].size(), 3u);
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(j["gravity"]["mean_direction"][k].get<double>(), e.mean_dir[k], 1e-12);
  EXPECT_NEAR(j["gravity"]["max_deviation_deg"].get<double>(), e.max_dev_deg, 1e-9);
  EXPECT_NEAR(j["gravity"]["angle_to_camera_down_deg"].get<double>(), e.down_deg, 1e-9);
  EXPECT_EQ(j["stamps"]["frames_with_stamp"], e.stamped);
  EXPECT_NEAR(j["stamps"]["mean_interval_s"].get<double>(), e.interval_s, 1e-12);
}

TEST_F(InspectTest, ExecutableExitCodes) {
  EXPECT_EQ(RunInspect(Quoted(dir_)).second, 0);
  EXPECT_EQ(RunInspect("--help").second, 0);
  EXPECT_EQ(RunInspect("").second, 2);                                  // no RECORDING
  EXPECT_EQ(RunInspect("--frame sideways " + Quoted(dir_)).second, 2);  // bad option value
  EXPECT_EQ(RunInspect(Quoted(dir_ / "absent")).second, 1);             // runtime failure
  fs::resize_file(dir_ / "frame_000011.pcd", 100);                      // truncated frame
  const auto [out, code] = RunInspect("--json " + Quoted(dir_));
  EXPECT_EQ(code, 1);
  EXPECT_TRUE(out.empty()) << out;  // no partial JSON on failure
}

TEST(MedianInPlace, MatchesASortedCopy) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> value(-5.0f, 5.0f);
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 10u, 101u, 1000u}) {
    std::vector<float> values(n);
    for (float& v : values) v = value(rng);
    if (n > 4) values[1] = values[2] = values[3];  // duplicates
    std::vector<float> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    const double expected =
        n % 2 == 1 ? sorted[n / 2] : 0.5 * (static_cast<double>(sorted[n / 2 - 1]) + sorted[n / 2]);
    EXPECT_EQ(MedianInPlace(values), expected) << n;
  }
}

TEST(SummaryBuilder, MixedResolutionsAndEmptyRecording) {
  SummaryBuilder empty;
  const RecordingSummary none = empty.Finish();
  EXPECT_EQ(none.frames, 0u);
  EXPECT_FALSE(none.range_median_m.has_value());
  EXPECT_TRUE(SummaryToJson(none)["range_m"]["median"].is_null());
  EXPECT_TRUE(SummaryToJson(none)["resolution"]["width"].is_null());

  SummaryBuilder builder;
  Frame a;
  a.width = 2;
  a.height = 1;
  a.points = {AtRange(1.0f), AtRange(3.0f)};
  builder.Add(a, 1.0);
  a.width = 3;
  a.points = {AtRange(4.0f), AtRange(5.0f), AtRange(6.0f)};
  a.meta.index = 1;
  builder.Add(a, 1.0);
  const RecordingSummary s = builder.Finish();
  EXPECT_FALSE(s.uniform_resolution);
  EXPECT_EQ(s.width, 2u);
  EXPECT_NEAR(*s.range_median_m, (2.0 + 5.0) / 2.0, 1e-6);
  EXPECT_FALSE(s.mean_frame_interval_s.has_value());
  EXPECT_TRUE(s.odometer_monotonic);  // 0, 0: never decreases
}

}  // namespace
}  // namespace etde::inspect
