// §4.1 linear-time band sampling: one pass, early stop, at most M points, one per cell, cells
// evenly spread, only valid in-band points; the warm variant: hint reuse, selection independent
// of the range noise, hints followed out of their band, the pass as the fallback.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <set>

#include "etde/band_sampling.h"
#include "etde/pose_fit.h"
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

// The warm variant's tests: a centred, level camera sees the whole circumference in both bands.
PipePose CentredPose() {
  PipePose pose = StraightPose();
  pose.dy = pose.dz = 0.0;
  pose.pitch = pose.yaw = 0.0;
  return pose;
}

// X_C at which the ray through `p` meets the pipe of `pose` (the test's own ray cast).
double TrueRayX(const PipePose& pose, const Eigen::Vector3f& p) {
  const Eigen::Vector3d dir = p.cast<double>().normalized();
  return test::StraightPipeRange(pose, dir) * dir.x();
}

// Hints from a cold pass over a frame of `pose`.
SamplingHints HintsAt(const Params& params, const PipePose& pose, std::uint64_t seed) {
  Frame frame;
  test::RenderStraightPipe(params.camera, pose, test::RaycastNoise::Default(), seed, frame);
  SampleSet cold;
  SampleBandPoints(frame, params.pose, params.bands, cold);
  SamplingHints hints;
  RecordHints(cold, frame, hints);
  return hints;
}

TEST(WarmBandSampling, TakesTheHintedPixelsAndVisitsAboutMPoints) {
  Params params;
  const PipePose pose = CentredPose();
  const SamplingHints hints = HintsAt(params, pose, 21);
  Frame frame;
  test::RenderStraightPipe(params.camera, pose, test::RaycastNoise::Default(), 22, frame);
  ASSERT_TRUE(hints.AppliesTo(frame, params.pose, params.bands));
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, hints, CylinderFromPose(pose), s);
  EXPECT_TRUE(s.warm);
  // Same pose: the cells fill from the hints alone (a dropout at a hint, 2 % here, is replaced
  // by a neighbour; a hint the cold pass took for its noisy X_C although its ray meets the wall
  // just outside the band is moved into it).
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.count, params.pose.num_points);
  EXPECT_EQ(s.hinted, s.count);
  std::set<std::pair<int, int>> used;
  for (int i = 0; i < s.count; ++i) {
    const BandSample& b = s.samples[i];
    EXPECT_TRUE(used.insert({b.band, b.cell}).second);
    EXPECT_EQ(CircumferentialCell(AngleOf(b), s.cells_per_band), b.cell);
    const int hint = hints.pixel[b.band * s.cells_per_band + b.cell];
    const PointXYZI& h = frame.points[hint];
    const float lo = s.band_lo[b.band], hi = s.band_hi[b.band];
    if (h.valid()) {
      // A hint whose ray meets the wall inside its band (clear of the edges) is taken as it is.
      const double x = TrueRayX(pose, {h.x, h.y, h.z});
      if (x > lo + 1e-4 && x < hi - 1e-4) {
        EXPECT_EQ(b.pixel, hint) << "cell " << b.cell;
      }
    }
    const double x = TrueRayX(pose, b.point);  // and every sample's ray is in its band
    EXPECT_GE(x, lo - 1e-4);
    EXPECT_LT(x, hi + 1e-4);
  }
  // About one visit per cell instead of ~20k for the cold pass (a neighbour try per dropout).
  EXPECT_LE(s.visited, std::size_t(2 * params.pose.num_points));
}

TEST(WarmBandSampling, SelectionDoesNotDependOnTheRangeNoise) {
  Params params;
  const PipePose pose = StraightPose();
  const SamplingHints hints = HintsAt(params, pose, 31);
  const EllipticCylinder previous = CylinderFromPose(pose);
  test::RaycastNoise strong;  // range noise only (no dropouts), ~4× the default, σ ≈ 2–20 mm
  strong.sigma0_m = 0.004;
  strong.sigma2_m = 0.012;
  std::vector<std::vector<int>> pixels;
  std::vector<float> first_x;
  for (std::uint64_t seed : {1, 2, 3}) {
    Frame frame;
    test::RenderStraightPipe(params.camera, pose, seed == 3 ? test::RaycastNoise{} : strong, seed,
                             frame);
    SampleSet s;
    SampleBandPoints(frame, params.pose, params.bands, hints, previous, s);
    ASSERT_TRUE(s.warm);
    // The hinted samples; a cell whose hint could not be kept (here: where the view cuts the
    // near band to a sliver) is left to the cold pass, which tests the measured X_C.
    EXPECT_GE(s.hinted, s.count - 4);
    std::vector<int> p;
    for (int i = 0; i < s.hinted; ++i) p.push_back(s.samples[i].pixel);
    pixels.push_back(p);
    first_x.push_back(s.samples[0].point.x());
    // Each hinted sample's ray meets the true pipe inside its band (the model is the truth).
    for (int i = 0; i < s.hinted; ++i) {
      const BandSample& b = s.samples[i];
      const double x = TrueRayX(pose, b.point);
      EXPECT_GE(x, s.band_lo[b.band] - 1e-4);
      EXPECT_LT(x, s.band_hi[b.band] + 1e-4);
    }
  }
  // Two noisy frames and a noise-free one: the same hinted pixels, only their ranges differ.
  EXPECT_EQ(pixels[0], pixels[1]);
  EXPECT_EQ(pixels[0], pixels[2]);
  EXPECT_NE(first_x[0], first_x[1]);
}

TEST(WarmBandSampling, FollowsHintsThatLeftTheirBand) {
  Params params;
  const PipePose before = CentredPose();
  const SamplingHints hints = HintsAt(params, before, 41);
  // The camera tilted by 1.5° and moved 8 mm: the far band's rays shift by up to ~0.15 m along
  // X_C, three times δ_B, so most far hints are now outside their band.
  PipePose after = before;
  after.pitch = DegToRad(1.5);
  after.dy = 0.008;
  Frame frame;
  test::RenderStraightPipe(params.camera, after, test::RaycastNoise::Default(), 42, frame);
  int left = 0;
  for (int slot = 0; slot < 2 * hints.cells_per_band; ++slot) {
    const int band = slot / hints.cells_per_band;
    const PointXYZI& p = frame.points[hints.pixel[slot]];
    if (!p.valid()) continue;
    const double x = TrueRayX(after, {p.x, p.y, p.z});
    left += !(x >= hints.band_lo[band] && x < hints.band_hi[band]);
  }
  ASSERT_GE(left, 8) << "the move must take hints out of their band";
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, hints, CylinderFromPose(after), s);
  ASSERT_TRUE(s.warm);
  // The tilt also narrows the near band's arc at the top of the view to a sliver: a cell may
  // be lost to the field of view. The Newton steps brought (nearly) all the others back into
  // their band, each in its own cell.
  EXPECT_GE(s.count, params.pose.num_points - 2);
  EXPECT_GE(s.hinted, s.count - 4);
  std::set<std::pair<int, int>> used;
  for (int i = 0; i < s.count; ++i) {
    const BandSample& b = s.samples[i];
    EXPECT_TRUE(used.insert({b.band, b.cell}).second);
    EXPECT_EQ(CircumferentialCell(AngleOf(b), s.cells_per_band), b.cell);
    if (i < s.hinted) {
      const double x = TrueRayX(after, b.point);
      EXPECT_GE(x, s.band_lo[b.band] - 1e-4);
      EXPECT_LT(x, s.band_hi[b.band] + 1e-4);
    }
  }
}

// Makes the (2·half + 1)² pixels around `pixel` invalid.
void BlankAround(Frame& frame, int pixel, int half) {
  const int row0 = pixel / int(frame.width), col0 = pixel % int(frame.width);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = std::max(0, row0 - half); r <= std::min(int(frame.height) - 1, row0 + half); ++r)
    for (int c = std::max(0, col0 - half); c <= std::min(int(frame.width) - 1, col0 + half); ++c)
      frame.points[std::size_t(r) * frame.width + c] = {nan, nan, nan, 0.0f};
}

TEST(WarmBandSampling, ReplacesALostHintNearby) {
  Params params;
  const PipePose pose = CentredPose();
  const SamplingHints hints = HintsAt(params, pose, 51);
  Frame frame;
  test::RenderStraightPipe(params.camera, pose, {}, 52, frame);
  // A 7×7 patch of dropouts around one far-band hint: neither it nor a 4-neighbour is left.
  const int cells = hints.cells_per_band;
  const int lost_slot = cells + 3;
  BlankAround(frame, hints.pixel[lost_slot], 3);
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, hints, CylinderFromPose(pose), s);
  ASSERT_TRUE(s.warm);
  EXPECT_TRUE(s.complete);
  EXPECT_EQ(s.hinted, s.count);  // found by the ring search, on the same ray test
  bool found = false;
  for (int i = 0; i < s.count; ++i) {
    const BandSample& b = s.samples[i];
    if (b.band * cells + b.cell != lost_slot) continue;
    found = true;
    EXPECT_NE(b.pixel, hints.pixel[lost_slot]);
    const int dr = b.pixel / int(frame.width) - hints.pixel[lost_slot] / int(frame.width);
    const int dc = b.pixel % int(frame.width) - hints.pixel[lost_slot] % int(frame.width);
    EXPECT_LE(std::max(std::abs(dr), std::abs(dc)), 4 + 3 * 48) << "near the hint";
    const double x = TrueRayX(pose, b.point);
    EXPECT_GE(x, s.band_lo[1] - 1e-4);
    EXPECT_LT(x, s.band_hi[1] + 1e-4);
  }
  EXPECT_TRUE(found);
}

TEST(WarmBandSampling, FallsBackToThePassBelowTheBudget) {
  Params params;
  const PipePose pose = CentredPose();
  const SamplingHints hints = HintsAt(params, pose, 53);
  Frame frame;
  test::RenderStraightPipe(params.camera, pose, {}, 54, frame);
  // 10 of the 32 far-band hints lost with a wide patch around each: 22 < 24 cells (75 %) are
  // left to the hints, below the budget rule, so the cold pass must look for the rest.
  const int cells = hints.cells_per_band;
  for (int k = 0; k < 10; ++k) BlankAround(frame, hints.pixel[cells + 3 * k], 7);
  SampleSet s;
  SampleBandPoints(frame, params.pose, params.bands, hints, CylinderFromPose(pose), s);
  ASSERT_TRUE(s.warm);
  EXPECT_EQ(s.hinted, 2 * cells - 10);
  EXPECT_GT(s.count, s.hinted);
  EXPECT_GE(s.band_count[1], (cells * kBudgetFilledPercent + 99) / 100);
  EXPECT_GT(s.visited, std::size_t(params.pose.num_points));
  // The pass's samples are found by the paper's test: measured X_C in the band, own cell.
  std::set<std::pair<int, int>> used;
  for (int i = 0; i < s.count; ++i) {
    const BandSample& b = s.samples[i];
    EXPECT_TRUE(used.insert({b.band, b.cell}).second);
    if (i < s.hinted) continue;
    EXPECT_GE(b.point.x(), s.band_lo[b.band]);
    EXPECT_LT(b.point.x(), s.band_hi[b.band]);
    EXPECT_EQ(CircumferentialCell(AngleOf(b), cells), b.cell);
  }
}

TEST(WarmBandSampling, HintsApplyOnlyToTheirBandsAndGeometry) {
  Params params;
  const PipePose pose = CentredPose();
  const SamplingHints hints = HintsAt(params, pose, 61);
  Frame frame;
  test::RenderStraightPipe(params.camera, pose, test::RaycastNoise::Default(), 62, frame);
  EXPECT_TRUE(hints.AppliesTo(frame, params.pose, params.bands));
  BandParams cut = params.bands;
  cut.pose_far_m = 1.0;  // a pose range cut short in front of a feature
  EXPECT_FALSE(hints.AppliesTo(frame, params.pose, cut));
  PoseParams more = params.pose;
  more.num_points = 128;
  EXPECT_FALSE(hints.AppliesTo(frame, more, params.bands));
  Frame smaller;
  CameraParams small = params.camera;
  small.width = 320;
  small.height = 240;
  test::RenderStraightPipe(small, pose, {}, 63, smaller);
  EXPECT_FALSE(hints.AppliesTo(smaller, params.pose, params.bands));
  // Where they do not apply the warm call is the cold pass, sample for sample.
  SampleSet warm, cold;
  SampleBandPoints(frame, params.pose, cut, hints, CylinderFromPose(pose), warm);
  SampleBandPoints(frame, params.pose, cut, cold);
  EXPECT_FALSE(warm.warm);
  ASSERT_EQ(warm.count, cold.count);
  for (int i = 0; i < warm.count; ++i) EXPECT_EQ(warm.samples[i].pixel, cold.samples[i].pixel);
  SamplingHints cleared = hints;
  cleared.Clear();
  EXPECT_FALSE(cleared.AppliesTo(frame, params.pose, params.bands));
}

}  // namespace
}  // namespace etde
