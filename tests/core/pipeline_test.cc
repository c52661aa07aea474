// The single-process pipeline (pose → partition → EDE + TDE → report) on closed-form frames,
// its determinism, and zero heap allocations per frame in steady state.
#include "etde/pipeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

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
  Params p;
  test::ElbowGeometry g;
  g.start_x = 1.25;
  test::TeeGeometry t;
  t.start_x = 1.35;
  const Frame frames[] = {RenderFrame(test::MakeElbowScene(g), g.pipe_radius, p, 1),
                          RenderFrame(test::MakeTeeScene(t), t.main_radius, p, 2)};
  EtdePipeline a(p), b(p);
  for (int warm = 0; warm < 2; ++warm)
    for (const Frame& f : frames) a.Process(f);
  std::uint64_t allocations = 0;
  for (int round = 0; round < 3; ++round) {
    for (const Frame& f : frames) {
      test::ScopedAllocationCount count;
      const FrameReport& ra = a.Process(f);
      allocations += count.count();
      const FrameReport rb = b.Process(f);  // a fresh pipeline on the same frames
      EXPECT_EQ(ra.pipe_type, rb.pipe_type);
      ASSERT_TRUE(ra.elbow && rb.elbow && ra.tee && rb.tee);
      EXPECT_EQ(ra.elbow->theta, rb.elbow->theta);
      EXPECT_EQ(ra.elbow->radius, rb.elbow->radius);
      EXPECT_EQ(ra.tee->radius, rb.tee->radius);
      EXPECT_EQ(ra.tee->distance, rb.tee->distance);
    }
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace etde
