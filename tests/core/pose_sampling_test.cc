// §4.1 linear-time band sampling: one pass, early stop, at most M points, one per cell, cells
// evenly spread, only valid in-band points.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "etde/band_sampling.h"
#include "support/pipe_raycast.h"

namespace etde {
namespace {

PipePose StraightPose() {
  PipePose pose;
  pose.d_max = 0.4842;
  pose.d_min = 0.4842;
  pose.pitch = DegToRad(1.5);
  pose.yaw = DegToRad(-2.0);
  pose.roll = DegToRad(30.0);
  pose.dy = 0.01;
  pose.dz = -0.015;
  return pose;
}

float AngleOf(const BandSample& s) {
  return std::atan2(s.point.z(), s.point.y());
}

TEST(BandSampling, OnePerCellInBandAtMostM) {
  Params params;
  Frame frame;
  test::RenderStraightPipe(params.camera, StraightPose(), test::RaycastNoise::Default(), 7, frame);
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, s);
  const int cells = params.pose.num_points / 2;
  EXPECT_EQ(s.cells_per_band, cells);
  ASSERT_LE(s.count, params.pose.num_points);
  std::set<std::pair<int, int>> used;
  for (int i = 0; i < s.count; ++i) {
    const BandSample& b = s.samples[i];
    EXPECT_TRUE(used.insert({b.band, b.cell}).second) << "cell used twice: " << b.cell;
    EXPECT_TRUE(b.point.allFinite());
    // In its band along X_C ...
    const double lo = b.band == 0 ? params.bands.pose_near_m
                                  : params.bands.pose_far_m - params.pose.band_thickness_m;
    EXPECT_GE(b.point.x(), lo - 1e-6);
    EXPECT_LT(b.point.x(), lo + params.pose.band_thickness_m + 1e-6);
    // ... and in its circumferential cell, by the angle's own definition.
    const double width = 2.0 * std::numbers::pi / cells;
    const double angle = AngleOf(b) + std::numbers::pi;
    EXPECT_GE(angle, b.cell * width - 1e-5);
    EXPECT_LE(angle, (b.cell + 1) * width + 1e-5);
  }
  EXPECT_EQ(s.band_count[0] + s.band_count[1], s.count);
}

TEST(BandSampling, FillsAllCellsAndStopsEarly) {
  Params params;
  Frame frame;
  test::RenderStraightPipe(params.camera, StraightPose(), test::RaycastNoise::Default(), 11, frame);
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, s);
  // Both bands see the whole circumference here, so every cell fills: M points, evenly spread
  // (exactly one per 360°/(M/2) sector in each band) ...
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.count, params.pose.num_points);
  EXPECT_EQ(s.band_count[0], params.pose.num_points / 2);
  EXPECT_EQ(s.band_count[1], params.pose.num_points / 2);
  // ... and the pass stopped long before the end of the frame (the interleaved order reaches
  // every angle early; a row-major scan would need the bottom rows).
  EXPECT_LT(s.visited, frame.size() / 4) << s.visited << " of " << frame.size();
}

TEST(BandSampling, EvenlySpreadWithLargerM) {
  Params params;
  params.pose.num_points = 128;
  Frame frame;
  PipePose centred = StraightPose();  // centred and level: both bands see the whole circle
  centred.dy = centred.dz = 0.0;
  centred.pitch = centred.yaw = 0.0;
  test::RenderStraightPipe(params.camera, centred, {}, 3, frame);
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, s);
  ASSERT_TRUE(s.complete);
  // Largest angular gap between neighbouring samples of a band: below two cell widths.
  for (int band = 0; band < 2; ++band) {
    std::vector<double> angles;
    for (int i = 0; i < s.count; ++i)
      if (s.samples[i].band == band) angles.push_back(AngleOf(s.samples[i]));
    std::sort(angles.begin(), angles.end());
    double gap = angles.front() + 2.0 * std::numbers::pi - angles.back();
    for (std::size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
    EXPECT_LT(gap, 2.0 * 2.0 * std::numbers::pi / s.cells_per_band) << "band " << band;
  }
}

// A frame where nothing but `count` chosen pixels is valid and in a band.
Frame SparseFrame(int width, int height, const std::vector<int>& pixels, float x) {
  Frame f;
  f.width = width;
  f.height = height;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  f.points.assign(std::size_t(width) * height, {nan, nan, nan, 0.0f});
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / pixels.size() - std::numbers::pi;
    f.points[pixels[k]] = {x, float(0.24 * std::cos(a)), float(0.24 * std::sin(a)), 1.0f};
  }
  return f;
}

TEST(BandSampling, SinglePassVisitsEveryPointOnceWhenCellsStayEmpty) {
  Params params;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    // Organized 640×480 and 97×61 (not multiples of the stride), and unorganized.
    const int w = trial % 3 == 0 ? 640 : (trial % 3 == 1 ? 97 : 5000);
    const int h = trial % 3 == 0 ? 480 : (trial % 3 == 1 ? 61 : 1);
    const int pixel = std::uniform_int_distribution<int>(0, w * h - 1)(rng);
    const Frame f = SparseFrame(w, h, {pixel}, 0.52f);
    SampleSet s;
    SampleBandPoints(f, params.pose, params.bands, s);
    // Cells stay empty, so the pass runs to the end: it saw every point exactly once (count
    // equals the frame size) and found the single in-band point wherever it was.
    EXPECT_FALSE(s.complete);
    EXPECT_EQ(s.visited, f.size());
    ASSERT_EQ(s.count, 1) << "pixel " << pixel << " of " << w << "x" << h;
    EXPECT_EQ(s.samples[0].band, 0);
  }
}

TEST(BandSampling, EarlyStopExactlyAtTheLastCell) {
  Params params;
  params.pose.num_points = 8;  // 4 cells per band
  std::vector<int> pixels;
  for (int k = 0; k < 4; ++k) pixels.push_back(8 + 64 * k);  // row 0, columns ≡ 0 mod 8
  Frame f = SparseFrame(640, 480, pixels, 0.52f);
  // The far band's points, one per quadrant, on the first sub-grid too.
  for (int k = 0; k < 4; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / 4 - std::numbers::pi;
    f.points[8 * 640 * (k + 1)] = {1.17f, float(0.24 * std::cos(a)), float(0.24 * std::sin(a)), 1};
  }
  SampleSet s;
  SampleBandPoints(f, params.pose, params.bands, s);
  ASSERT_TRUE(s.complete);
  EXPECT_EQ(s.count, 8);
  // All eight lie on the first sub-grid (rows and columns ≡ 0 mod 8), the last at row 32,
  // column 0: the pass stops right there, after 4 sub-grid rows of 80 points and one more.
  EXPECT_EQ(s.visited, std::size_t(4 * 80 + 1));
}

TEST(BandSampling, BudgetRuleGivesUpOnCellsTheViewCuts) {
  Params params;
  PipePose centred = StraightPose();
  centred.dy = centred.dz = 0.0;
  centred.pitch = centred.yaw = 0.0;
  Frame frame;
  test::RenderStraightPipe(params.camera, centred, {}, 3, frame);
  // Blank one near-band cell (as if the field of view cut it): it can never fill.
  const int cells = params.pose.num_points / 2;
  for (PointXYZI& p : frame.points) {
    if (p.valid() && p.x < 0.6f && CircumferentialCell(std::atan2(p.z, p.y), cells) == 5)
      p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
  }
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, s);
  EXPECT_FALSE(s.complete);
  EXPECT_TRUE(s.budget_stop);
  // Exactly the first kBudgetSubgrids sub-grids of 80 × 60 points were read: 1/8 of the frame.
  EXPECT_EQ(s.visited, std::size_t(kBudgetSubgrids) * 80 * 60);
  EXPECT_EQ(s.band_count[0], cells - 1);
  EXPECT_EQ(s.band_count[1], cells);
}

TEST(BandSampling, InvalidAndOutOfBandPointsNeverSampled) {
  Params params;
  Frame frame;
  test::RaycastNoise noise;
  noise.dropout_fraction = 0.5;
  test::RenderStraightPipe(params.camera, StraightPose(), noise, 9, frame);
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, s);
  EXPECT_GT(s.count, 0);
  for (int i = 0; i < s.count; ++i) EXPECT_TRUE(s.samples[i].point.allFinite());

  const Frame empty = SparseFrame(64, 48, {}, 0.0f);
  SampleBandPoints(empty, params.pose, params.bands, s);
  EXPECT_EQ(s.count, 0);
  EXPECT_EQ(s.visited, empty.size());
  const Frame outside = SparseFrame(64, 48, {10, 20, 30}, 0.8f);  // between the bands
  SampleBandPoints(outside, params.pose, params.bands, s);
  EXPECT_EQ(s.count, 0);
}

}  // namespace
}  // namespace etde
