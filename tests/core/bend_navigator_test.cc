// BendNavigator: the state through an elbow from fused reports and the odometer, l_E from inside
// the bend on ray-cast frames of a torus (tests/support/feature_clouds, independent of the
// navigator), ApplyBend, and no allocation per frame.
#include "etde/bend_navigator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/alloc_counter.h"
#include "support/feature_clouds.h"

namespace etde {
namespace {

constexpr double kR = 0.2421;  // pipe radius r_E

// A fused report of frame `k` at `odometer` classified elbow with Δx_E = `distance`.
FrameReport ElbowReport(std::uint64_t k, double odometer, double distance, double theta,
                        double radius) {
  FrameReport r;
  r.frame_index = k;
  r.odometer_m = odometer;
  r.pose.status = PoseStatus::kOk;
  r.pose.pose = test::AxisPose(kR);
  r.pipe_type = PipeType::kElbow;
  ElbowEstimate e;
  e.frame_index = k;
  e.detected = true;
  e.distance = distance;
  e.theta = theta;
  e.radius = radius;
  r.elbow = e;
  return r;
}

FrameMeta Meta(std::uint64_t k, double odometer) {
  FrameMeta m;
  m.index = k;
  m.odometer_m = odometer;
  return m;
}

// Reports for frames 0..n-1 approaching an elbow starting at odometer `start` (Δx_E measured
// from `first` on, 0.05 m per frame), with the given θ_E and R_E.
std::uint64_t Approach(BendNavigator& nav, double start, double first, int n, double theta,
                       double radius) {
  std::uint64_t k = 0;
  for (; k < static_cast<std::uint64_t>(n); ++k) {
    const double odo = first + 0.05 * static_cast<double>(k);
    nav.Update(Meta(k, odo));
    nav.Observe(ElbowReport(k, odo, start - odo, theta, radius));
  }
  return k;
}

TEST(BendNavigator, StatesThroughABendFromTheOdometer) {
  Params params;
  params.bend.wheel_path = false;  // the odometer reads the centreline arc
  BendNavigator nav(params);
  EXPECT_EQ(nav.Update(Meta(0, 3.0)).state, BendState::kNone);
  const double start = 6.0, radius = 0.762;
  std::uint64_t k = Approach(nav, start, 4.5, 10, 0.2, radius);
  const BendReport& a = nav.Update(Meta(k, 5.4));
  ASSERT_EQ(a.state, BendState::kApproaching);
  EXPECT_NEAR(*a.start_distance_m, 0.6, 1e-9);
  EXPECT_NEAR(*a.theta, 0.2, 1e-9);
  EXPECT_NEAR(*a.radius, radius, 1e-9);
  EXPECT_FALSE(a.arc_m);
  const BendReport& in = nav.Update(Meta(++k, 6.25));
  ASSERT_EQ(in.state, BendState::kInside);
  EXPECT_NEAR(*in.arc_m, 0.25, 1e-9);
  EXPECT_FALSE(in.length);  // nothing measured it: unknown, and so is the remaining arc
  EXPECT_FALSE(in.remaining_m);
  // Reports of frames inside are not evidence (their values are the navigator's own).
  nav.Observe(ElbowReport(k, 6.25, -0.25, 1.0, 3.0));
  EXPECT_NEAR(*nav.Update(Meta(++k, 6.3)).radius, radius, 1e-9);
  // l_E unknown: inside until δ_xE before half a turn, π R_E, then leaving until re-acquired.
  const double leave = start + std::numbers::pi * radius - params.elbow.xband_width_m;
  EXPECT_EQ(nav.Update(Meta(++k, leave - 0.01)).state, BendState::kInside);
  EXPECT_EQ(nav.Update(Meta(++k, leave + 0.01)).state, BendState::kLeaving);
  EXPECT_EQ(nav.Update(Meta(++k, 9.0)).state, BendState::kLeaving);
  nav.Reacquired();
  EXPECT_EQ(nav.report().state, BendState::kNone);
  EXPECT_EQ(nav.Update(Meta(++k, 9.1)).state, BendState::kNone);
}

TEST(BendNavigator, LengthFromTheStraightPipeBoundsTheBend) {
  Params params;
  BendNavigator nav(params);
  std::uint64_t k = 0;
  for (; k < 5; ++k) {
    const double odo = 5.0 + 0.05 * static_cast<double>(k);
    FrameReport r = ElbowReport(k, odo, 6.0 - odo, 0.0, 0.762);
    r.elbow->length = 0.60;
    nav.Update(Meta(k, odo));
    nav.Observe(r);
  }
  const BendReport& in = nav.Update(Meta(k, 6.2));
  ASSERT_EQ(in.state, BendState::kInside);
  EXPECT_NEAR(*in.length, 0.60, 1e-9);
  EXPECT_NEAR(*in.remaining_m, 0.40, 1e-9);
  EXPECT_EQ(nav.Update(Meta(++k, 6.49)).state, BendState::kInside);
  EXPECT_EQ(nav.Update(Meta(++k, 6.51)).state, BendState::kLeaving);  // δ_xE before the end
}

// The wheel rolls on the wall: on the extrados (ω − θ_E = 180°) its path has radius R_E + r, on
// the intrados R_E − r; the arc travelled on the centreline is the odometer's × R_E / path.
TEST(BendNavigator, OdometerCorrectedForTheWheelPath) {
  const double radius = 0.762;
  struct Case {
    double roll_deg, theta_deg, path;
  };
  for (const Case& c : {Case{0, 0, radius},           // wheel at the bottom, bend right
                        Case{90, 0, radius + kR},     // roll 90: wheel toward −Y, the extrados
                        Case{-90, 0, radius - kR},    // wheel toward +Y, the intrados
                        Case{0, 90, radius - kR}}) {  // bend down onto the wheel
    Params params;
    BendNavigator nav(params);
    std::uint64_t k = 0;
    for (; k < 5; ++k) {
      const double odo = 5.0 + 0.05 * static_cast<double>(k);
      FrameReport r = ElbowReport(k, odo, 6.0 - odo, DegToRad(c.theta_deg), radius);
      r.pose.pose.roll = DegToRad(c.roll_deg);
      nav.Update(Meta(k, odo));
      nav.Observe(r);
    }
    ASSERT_EQ(nav.Update(Meta(k, 6.0)).state, BendState::kInside);
    const BendReport& b = nav.Update(Meta(++k, 6.2));  // the odometer read 0.2 m in the bend
    ASSERT_TRUE(b.arc_m);
    EXPECT_NEAR(*b.arc_m, 0.2 * radius / c.path, 1e-9) << "roll " << c.roll_deg;
  }
}

TEST(BendNavigator, DisabledReportsNothing) {
  Params params;
  params.bend.enabled = false;
  BendNavigator nav(params);
  Approach(nav, 6.0, 4.5, 10, 0.0, 0.762);
  EXPECT_EQ(nav.Update(Meta(20, 5.5)).state, BendState::kNone);
  EXPECT_EQ(nav.Update(Meta(21, 6.5)).state, BendState::kNone);
}

TEST(BendNavigator, TooLittleEvidenceStartsNoBend) {
  Params params;
  BendNavigator nav(params);
  // Two reports (a short false detection): fewer than kMinStartFrames.
  Approach(nav, 6.0, 4.5, BendNavigator::kMinStartFrames - 1, 0.0, 0.762);
  for (std::uint64_t k = 10; k < 100; ++k)
    EXPECT_EQ(nav.Update(Meta(k, 4.5 + 0.05 * static_cast<double>(k))).state, BendState::kNone);
  // Stale evidence is forgotten: one more report much later does not complete it.
  nav.Observe(ElbowReport(100, 10.0, 1.5, 0.0, 0.762));
  EXPECT_EQ(nav.Update(Meta(101, 10.05)).state, BendState::kNone);
}

struct InsideCase {
  double bend_radius, bend_angle_deg, theta_deg;
};

class BendLengthInside : public testing::TestWithParam<InsideCase> {};

// The camera on the centreline `arc` into the bend, aligned with its tangent: the scene seen
// from there is an elbow starting at the camera (x = 0) with the remaining turn. At S_E the
// following straight's extrados of a 90° bend lies 37–50° off the axis, outside the 69° × 51°
// view: it comes into view part of the way through the bend. The camera steps through the bend
// in twentieths of l_E; the length must be measured before 60 % of the bend, within 3 %.
TEST_P(BendLengthInside, MeasuresTheLengthFromTheFollowingStraight) {
  const InsideCase c = GetParam();
  Params params;
  params.bend.wheel_path = false;  // the odometer below is the centreline arc
  params.camera.width = 320;       // half resolution, N_p 2: the same points per frame, faster
  params.camera.height = 240;
  params.point_skip = 2;
  const double theta = DegToRad(c.theta_deg);
  const double angle = DegToRad(c.bend_angle_deg);
  const double length = c.bend_radius * angle;
  BendNavigator nav(params);
  const double start = 6.0;
  std::uint64_t k = Approach(nav, start, 5.0, 6, theta, c.bend_radius);
  Frame frame;
  double arc = 0.0;
  for (int step = 1; step <= 12 && !nav.report().length; ++step) {
    arc = length * step / 20.0;
    test::ElbowGeometry g;
    g.pipe_radius = kR;
    g.start_x = 0.0;
    g.bend_radius = c.bend_radius;
    g.bend_angle = angle - arc / c.bend_radius;
    g.theta = theta;
    test::RenderScene(test::MakeElbowScene(g), params.camera, test::AxisPose(kR), frame);
    frame.meta = Meta(k++, start + arc);
    ASSERT_EQ(nav.Update(frame.meta).state, BendState::kInside);
    nav.MeasureInside(frame, test::AxisPose(kR));
  }
  const BendReport& b = nav.report();
  ASSERT_TRUE(b.length) << "l_E not measured in the first 60 % of the bend";
  EXPECT_NEAR(*b.length, length, 0.03 * length) << "first measured at arc " << arc;
  EXPECT_NEAR(*b.remaining_m, *b.length - arc, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Bends, BendLengthInside,
                         testing::Values(InsideCase{0.762, 90, 0},     // 1.5D, right
                                         InsideCase{0.508, 90, 180},   // 1D, left
                                         InsideCase{1.524, 90, 90},    // 3D, down
                                         InsideCase{2.540, 90, -150},  // 5D
                                         InsideCase{0.762, 45, 30}));  // 45°

TEST(BendNavigator, ApplyBendReplacesTheEstimateOnlyInside) {
  FrameReport r = ElbowReport(7, 6.3, 1.7, 2.0, 3.8);  // the outside view gone wild
  r.pipe_type = PipeType::kStraight;
  BendReport bend;
  bend.state = BendState::kApproaching;
  FrameReport untouched = r;
  ApplyBend(bend, untouched);
  EXPECT_EQ(untouched.pipe_type, PipeType::kStraight);
  EXPECT_NEAR(*untouched.elbow->radius, 3.8, 1e-12);
  EXPECT_EQ(untouched.bend.state, BendState::kApproaching);

  bend.state = BendState::kInside;
  bend.arc_m = 0.3;
  bend.theta = 0.1;
  bend.radius = 0.76;
  ApplyBend(bend, r);
  EXPECT_EQ(r.pipe_type, PipeType::kElbow);
  EXPECT_NEAR(*r.elbow->distance, -0.3, 1e-12);
  EXPECT_NEAR(*r.elbow->theta, 0.1, 1e-12);
  EXPECT_NEAR(*r.elbow->radius, 0.76, 1e-12);
  EXPECT_FALSE(r.elbow->length);  // unknown stays unknown
}

TEST(BendNavigator, NoAllocationPerFrame) {
  Params params;
  BendNavigator nav(params);
  test::ElbowGeometry g;
  g.start_x = 0.0;
  g.bend_angle = std::numbers::pi / 2 - 0.3 / g.bend_radius;
  Frame frame;
  test::RenderScene(test::MakeElbowScene(g), params.camera, test::AxisPose(kR), frame);
  std::uint64_t k = Approach(nav, 6.0, 5.0, 6, 0.0, g.bend_radius);
  frame.meta = Meta(k, 6.3);
  nav.Update(frame.meta);
  nav.MeasureInside(frame, test::AxisPose(kR));
  test::ScopedAllocationCount count;
  for (int i = 0; i < 10; ++i) {
    frame.meta = Meta(++k, 6.3 + 0.001 * i);
    nav.Observe(ElbowReport(k - 1, 6.3, -0.3, 0.0, 0.762));
    nav.Update(frame.meta);
    nav.MeasureInside(frame, test::AxisPose(kR));
  }
  EXPECT_EQ(count.count(), 0u);
  EXPECT_TRUE(nav.report().length);
}

}  // namespace
}  // namespace etde
