// The single-process pipeline (pose → partition → EDE + TDE → report) on closed-form frames,
// its determinism, and zero heap allocations per frame in steady state.
#include "etde/pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/alloc_counter.h"
#include "support/feature_clouds.h"

namespace etde {
namespace {

double AngleDiffDeg(double a, double b) {
  return RadToDeg(std::remainder(a - b, 2.0 * std::numbers::pi));
}

// A frame of `scene` from a rolled, slightly tilted camera off the axis; gravity is SCS +Z
// expressed in the camera frame.
Frame RenderFrame(const test::TubeScene& scene, double r, const Params& p, std::uint64_t index) {
  PipePose pose = test::AxisPose(r);
  pose.roll = DegToRad(30.0);
  pose.pitch = DegToRad(1.0);
  pose.yaw = DegToRad(-1.0);
  pose.dy = 0.01;
  pose.dz = -0.01;
  Frame frame;
  test::RenderScene(scene, p.camera, pose, frame);
  frame.meta.index = index;
  frame.meta.odometer_m = 0.05 * static_cast<double>(index);
  frame.meta.gravity = pose.Rotation().transpose() * Eigen::Vector3d::UnitZ();
  return frame;
}

TEST(EtdePipeline, ClassifiesAndEstimatesClosedFormFeatures) {
  Params p;  // defaults: N_p = 8
  EtdePipeline pipeline(p);

  test::ElbowGeometry straight;
  straight.start_x = 40.0;
  const FrameReport& s =
      pipeline.Process(RenderFrame(test::MakeElbowScene(straight), 0.2421, p, 1));
  ASSERT_TRUE(s.pose.ok()) << ToString(s.pose.status);
  EXPECT_EQ(s.pipe_type, PipeType::kStraight);
  EXPECT_EQ(s.frame_index, 1u);
  ASSERT_TRUE(s.elbow && s.tee);
  EXPECT_FALSE(s.elbow->detected);
  EXPECT_FALSE(s.tee->detected);

  test::ElbowGeometry g;
  g.start_x = 1.25;  // pose band 0.5–1.2 m still straight; T_E at 1.9 m
  g.theta = DegToRad(150.0);
  const FrameReport& e =
      pipeline.Process(RenderFrame(test::MakeElbowScene(g), g.pipe_radius, p, 2));
  ASSERT_TRUE(e.pose.ok());
  EXPECT_EQ(e.pipe_type, PipeType::kElbow);
  ASSERT_TRUE(e.elbow && e.elbow->theta && e.elbow->radius && e.elbow->distance);
  // Through the pose fit: the tolerances include its error (a few mm, a few 0.1°).
  EXPECT_LT(std::abs(AngleDiffDeg(*e.elbow->theta, g.theta)), 1.0);
  EXPECT_NEAR(*e.elbow->radius, g.bend_radius, 0.03 * g.bend_radius);
  EXPECT_NEAR(*e.elbow->distance, g.start_x, 0.03);

  test::TeeGeometry t;
  t.start_x = 1.35;
  t.theta = DegToRad(-60.0);
  const FrameReport& te = pipeline.Process(RenderFrame(test::MakeTeeScene(t), t.main_radius, p, 3));
  ASSERT_TRUE(te.pose.ok());
  EXPECT_EQ(te.pipe_type, PipeType::kTee);
  ASSERT_TRUE(te.tee && te.tee->theta && te.tee->radius && te.tee->distance && te.tee->length);
  EXPECT_LT(std::abs(AngleDiffDeg(*te.tee->theta, t.theta)), 1.0);
  EXPECT_NEAR(*te.tee->radius, t.branch_radius, 0.03 * t.branch_radius);
  EXPECT_NEAR(*te.tee->distance, t.start_x, 0.03);
}

// The camera pose of RenderFrame, at an explicit odometer reading.
Frame RenderAt(const test::TubeScene& scene, double r, const Params& p, std::uint64_t index,
               double odometer) {
  Frame frame = RenderFrame(scene, r, p, index);
  frame.meta.odometer_m = odometer;
  return frame;
}

// Angle between the fitted and the true pipe axis, in the camera frame, degrees.
double AxisTiltDeg(const PipePose& fitted, const PipePose& truth) {
  const Eigen::Vector3d a = fitted.Rotation().transpose() * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d b = truth.Rotation().transpose() * Eigen::Vector3d::UnitX();
  return RadToDeg(std::acos(std::min(1.0, a.dot(b))));
}

TEST(EtdePipeline, ElbowInsideTheConfiguredPoseRangeNoLongerTiltsThePose) {
  // The camera approaches an elbow (θ_E 40°): S_E at 1.3 m (outside the pose range 0.5–1.2 m),
  // then 0.35 m farther on at 0.95 m (inside it), then at 0.6 m (too little straight pipe left).
  Params p;  // defaults: pose_range enabled, margin 0.1 m, min_span 0.2 m
  Params paper = p;
  paper.pose_range.enabled = false;
  EtdePipeline aware(p), fixed(paper);
  PipePose truth = test::AxisPose(0.2421);
  truth.roll = DegToRad(30.0);
  truth.pitch = DegToRad(1.0);
  truth.yaw = DegToRad(-1.0);
  truth.dy = 0.01;
  truth.dz = -0.01;
  auto elbow_at = [&](double start_x, std::uint64_t index, double odometer) {
    test::ElbowGeometry g;
    g.start_x = start_x;
    g.theta = DegToRad(40.0);
    return RenderAt(test::MakeElbowScene(g), g.pipe_radius, p, index, odometer);
  };

  const Frame far = elbow_at(1.3, 1, 0.0);
  const FrameReport& a1 = aware.Process(far);
  fixed.Process(far);
  ASSERT_EQ(a1.pipe_type, PipeType::kElbow);
  ASSERT_TRUE(a1.elbow->distance);
  EXPECT_NEAR(*a1.elbow->distance, 1.3, 0.03);
  EXPECT_EQ(aware.pose_range().action, PoseRangeAction::kFitConfigured);

  const Frame inside = elbow_at(0.95, 2, 0.35);
  const FrameReport a2 = aware.Process(inside);
  const FrameReport f2 = fixed.Process(inside);
  // Predicted S_E ≈ 0.95 m: the range is cut to end ≈ 0.85 m, before the elbow.
  EXPECT_EQ(aware.pose_range().action, PoseRangeAction::kFitCut);
  EXPECT_NEAR(aware.pose_range().range.far_m, 0.85, 0.03);
  ASSERT_TRUE(a2.pose.ok() && f2.pose.ok());
  EXPECT_FALSE(a2.pose_held);
  // Noise-free straight pipe in the cut range: the fit is the true pose (as on plain pipe).
  EXPECT_LT(AxisTiltDeg(a2.pose.pose, truth), 0.05);
  EXPECT_NEAR(a2.pose.pose.dy, truth.dy, 0.001);
  EXPECT_NEAR(a2.pose.pose.dz, truth.dz, 0.001);
  // The paper's fixed range fits 0.25 m of the bend as straight pipe and is tilted by it.
  EXPECT_GT(AxisTiltDeg(f2.pose.pose, truth), 0.3);
  ASSERT_EQ(a2.pipe_type, PipeType::kElbow);
  ASSERT_TRUE(a2.elbow->theta && a2.elbow->distance && a2.elbow->radius);
  EXPECT_LT(std::abs(AngleDiffDeg(*a2.elbow->theta, DegToRad(40.0))), 0.5);
  EXPECT_NEAR(*a2.elbow->distance, 0.95, 0.01);
  EXPECT_NEAR(*a2.elbow->radius, 0.762, 0.01 * 0.762);

  // S_E at 0.6 m: hold the last trusted pose; the ETDE band follows the elbow (T_E at
  // S_E + 0.654 m = 1.25 m would be at the band's edge), so R_E and Δx_E stay known.
  const FrameReport a3 = aware.Process(elbow_at(0.6, 3, 0.7));
  EXPECT_EQ(aware.pose_range().action, PoseRangeAction::kHold);
  EXPECT_TRUE(a3.pose_held);
  ASSERT_TRUE(a3.pose.ok());
  EXPECT_EQ(a3.pose.pose.pitch, a2.pose.pose.pitch);
  EXPECT_EQ(a3.pose.pose.dy, a2.pose.pose.dy);
  EXPECT_LT(aware.pose_range().etde_near_m, 0.6);
  ASSERT_EQ(a3.pipe_type, PipeType::kElbow);
  ASSERT_TRUE(a3.elbow->theta && a3.elbow->distance && a3.elbow->radius);
  EXPECT_LT(std::abs(AngleDiffDeg(*a3.elbow->theta, DegToRad(40.0))), 0.5);
  EXPECT_NEAR(*a3.elbow->distance, 0.6, 0.01);
  EXPECT_NEAR(*a3.elbow->radius, 0.762, 0.01 * 0.762);
}

TEST(EtdePipeline, UntrustedPoseReportsStraightWithNothingEstimated) {
  // A frame with no valid point: the pose fit fails, EDE/TDE get empty items marked untrusted.
  Params p;
  EtdePipeline pipeline(p);
  Frame frame;
  frame.width = 640;
  frame.height = 480;
  frame.points.assign(640u * 480u, PointXYZI{NAN, NAN, NAN, 0.0f});
  frame.meta.index = 9;
  const FrameReport& r = pipeline.Process(frame);
  EXPECT_FALSE(r.pose.ok());
  EXPECT_EQ(r.frame_index, 9u);
  EXPECT_EQ(r.pipe_type, PipeType::kStraight);
  ASSERT_TRUE(r.elbow && r.tee);
  EXPECT_FALSE(r.elbow->detected || r.elbow->theta || r.elbow->radius);
  EXPECT_FALSE(r.tee->detected || r.tee->theta || r.tee->radius);
}

TEST(EtdePipeline, DeterministicAndAllocationFreeInSteadyState) {
  // An elbow approached over 0.5 m (its start moving from 1.25 m into the pose range, so the pose
  // range is configured, then cut, then held), then a tee; frame indices and odometer increase.
  Params p;
  std::vector<Frame> frames;
  for (int k = 0; k < 6; ++k) {
    test::ElbowGeometry g;
    g.start_x = 1.25 - 0.1 * k;
    frames.push_back(RenderAt(test::MakeElbowScene(g), g.pipe_radius, p, k, 0.1 * k));
  }
  test::TeeGeometry t;
  t.start_x = 1.35;
  frames.push_back(RenderAt(test::MakeTeeScene(t), t.main_radius, p, 6, 20.0));
  EtdePipeline a(p), b(p);  // two pipelines fed the same sequence
  std::uint64_t allocations = 0;
  int held = 0, cut = 0;
  for (int round = 0; round < 2; ++round) {
    for (Frame& f : frames) {
      f.meta.index += round * frames.size();  // the second round continues the stream
      f.meta.odometer_m += round * 100.0;
      test::ScopedAllocationCount count;
      const FrameReport& ra = a.Process(f);
      if (round > 0) allocations += count.count();  // steady state: after the first round
      const FrameReport rb = b.Process(f);
      held += ra.pose_held;
      cut += a.pose_range().action == PoseRangeAction::kFitCut;
      EXPECT_EQ(a.pose_range().action, b.pose_range().action);
      EXPECT_EQ(ra.pose_held, rb.pose_held);
      EXPECT_EQ(ra.pose.pose.pitch, rb.pose.pose.pitch);
      EXPECT_EQ(ra.pipe_type, rb.pipe_type);
      ASSERT_TRUE(ra.elbow && rb.elbow && ra.tee && rb.tee);
      EXPECT_EQ(ra.elbow->theta, rb.elbow->theta);
      EXPECT_EQ(ra.elbow->radius, rb.elbow->radius);
      EXPECT_EQ(ra.elbow->distance, rb.elbow->distance);
      EXPECT_EQ(ra.tee->radius, rb.tee->radius);
      EXPECT_EQ(ra.tee->distance, rb.tee->distance);
    }
  }
  EXPECT_GT(held, 0);
  EXPECT_GT(cut, 0);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace etde
