// Partition of the ETDE band into the EDE and TDE work items (§4.2, §5).
#include "etde/partition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "etde/elbow_estimator.h"
#include "support/feature_clouds.h"

namespace etde {
namespace {

PipePose TiltedPose(double r) {
  PipePose pose = test::AxisPose(r);
  pose.roll = DegToRad(35.0);
  pose.pitch = DegToRad(-1.5);
  pose.yaw = DegToRad(2.0);
  pose.dy = -0.03;
  pose.dz = 0.02;
  return pose;
}

TEST(EtdePartitioner, SplitsTheBandIntoAllPointsAndOuterOutliers) {
  test::TeeGeometry g;
  Params p;
  const PipePose pose = TiltedPose(g.main_radius);
  Frame frame;
  test::RenderScene(test::MakeTeeScene(g), p.camera, pose, frame);
  frame.meta.index = 42;
  frame.meta.stamp_ns = 123456789;
  frame.meta.odometer_m = 17.5;
  PoseResult result;
  result.status = PoseStatus::kOk;
  result.pose = pose;

  EtdePartitioner partitioner(p);
  ElbowWorkItem elbow;
  TeeWorkItem tee;
  partitioner.ReserveWorkItems(elbow, tee);
  // N_p = 8 selects every 4th row × every 2nd column (point_skip.h): 120 × 320 points at most.
  EXPECT_EQ(elbow.points.capacity(), (480u / 4u) * (640u / 2u));
  partitioner.Partition(frame, result, elbow, tee);

  EXPECT_TRUE(elbow.header.pose_ok);
  EXPECT_EQ(elbow.header.frame_index, 42u);
  EXPECT_EQ(tee.header.stamp_ns, 123456789);
  EXPECT_DOUBLE_EQ(tee.header.odometer_m, 17.5);
  EXPECT_DOUBLE_EQ(elbow.header.pipe.d_max, pose.d_max);

  // Independent expectation: transform the pixels of every 4th row and 2nd column (N_p = 8,
  // point_skip.h) with the pose by hand.
  const Eigen::Matrix3d rot = pose.Rotation();
  std::size_t expected_band = 0, expected_outer = 0;
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if ((i / frame.width) % 4 != 0 || (i % frame.width) % 2 != 0) continue;
    const PointXYZI& c = frame.points[i];
    if (!c.valid()) continue;
    const Eigen::Vector3d s = rot * Eigen::Vector3d(c.x, c.y, c.z) + pose.Translation();
    if (!(s.x() >= p.bands.etde_near_m && s.x() < p.bands.etde_far_m)) continue;
    ++expected_band;
    expected_outer += std::hypot(s.y(), s.z()) > g.main_radius + p.detection.wall_margin_m;
  }
  EXPECT_NEAR(static_cast<double>(elbow.points.size()), static_cast<double>(expected_band), 2.0);
  EXPECT_NEAR(static_cast<double>(tee.points.size()), static_cast<double>(expected_outer), 2.0);
  EXPECT_GT(tee.points.size(), 50u);
  for (const ScsPoint& s : elbow.points) {
    EXPECT_GE(s.x, p.bands.etde_near_m);
    EXPECT_LT(s.x, p.bands.etde_far_m);
  }
  for (const ScsPoint& s : tee.points)
    EXPECT_GT(std::hypot(s.y, s.z), g.main_radius + p.detection.wall_margin_m - 1e-6);
}

TEST(EtdePartitioner, BandNearEndFollowsTheGivenValue) {
  // The band that follows an elbow (PoseRangeDecision::etde_near_m): [0.8, 2.0) instead of
  // [1.2, 2.0); on plain pipe the extra 0.4 m holds points, and nothing nearer than 0.8 m passes.
  test::ElbowGeometry g;
  g.start_x = 30.0;
  Params p;
  Frame frame;
  test::RenderScene(test::MakeElbowScene(g), p.camera, test::AxisPose(g.pipe_radius), frame);
  PoseResult result;
  result.status = PoseStatus::kOk;
  result.pose = test::AxisPose(g.pipe_radius);
  EtdePartitioner partitioner(p);
  ElbowWorkItem configured, followed;
  TeeWorkItem tee;
  partitioner.ReserveWorkItems(configured, tee);
  partitioner.ReserveWorkItems(followed, tee);
  partitioner.Partition(frame, result, configured, tee);
  partitioner.Partition(frame, result, 0.8, followed, tee);
  std::size_t in_configured = 0;
  for (const ScsPoint& s : followed.points) {
    EXPECT_GE(s.x, 0.8);
    EXPECT_LT(s.x, p.bands.etde_far_m);
    in_configured += s.x >= p.bands.etde_near_m;
  }
  EXPECT_EQ(in_configured, configured.points.size());
  EXPECT_GT(followed.points.size(), configured.points.size() + 100u);
}

TEST(EtdePartitioner, UntrustedPoseGivesEmptyItemsMarkedInTheHeader) {
  Params p;
  Frame frame;
  test::RenderScene(test::MakeTeeScene({}), p.camera, test::AxisPose(0.2421), frame);
  frame.meta.index = 7;
  PoseResult result;
  result.status = PoseStatus::kNoConvergence;
  result.pose = test::AxisPose(0.2421);
  EtdePartitioner partitioner(p);
  ElbowWorkItem elbow;
  TeeWorkItem tee;
  partitioner.ReserveWorkItems(elbow, tee);
  partitioner.Partition(frame, result, elbow, tee);
  EXPECT_FALSE(elbow.header.pose_ok);
  EXPECT_FALSE(tee.header.pose_ok);
  EXPECT_EQ(elbow.header.frame_index, 7u);
  EXPECT_TRUE(elbow.points.empty());
  EXPECT_TRUE(tee.points.empty());
}

TEST(EtdePartitioner, ElbowEstimatesInTheScsUnderATiltedRolledCamera) {
  // Through the partition (TransformToScs with the true pose) the elbow comes out in the SCS:
  // same tolerances as with the camera on the axis.
  test::ElbowGeometry g;
  g.bend_angle = DegToRad(45.0);
  g.theta = DegToRad(-120.0);
  g.start_x = 1.0;
  Params p;
  p.point_skip = 1;
  const PipePose pose = TiltedPose(g.pipe_radius);
  Frame frame;
  test::RenderScene(test::MakeElbowScene(g), p.camera, pose, frame);
  PoseResult result;
  result.status = PoseStatus::kOk;
  result.pose = pose;
  EtdePartitioner partitioner(p);
  ElbowWorkItem elbow;
  TeeWorkItem tee;
  partitioner.ReserveWorkItems(elbow, tee);
  partitioner.Partition(frame, result, elbow, tee);
  ElbowEstimator ede(p);
  const ElbowEstimate& e = ede.Process(elbow);
  ASSERT_TRUE(e.detected);
  ASSERT_TRUE(e.theta && e.radius && e.distance && e.length);
  EXPECT_LT(std::abs(RadToDeg(std::remainder(*e.theta - g.theta, 2.0 * std::numbers::pi))), 0.5);
  EXPECT_NEAR(*e.radius, g.bend_radius, 0.01 * g.bend_radius);
  EXPECT_NEAR(*e.distance, g.start_x, 0.01 * g.start_x);
  EXPECT_NEAR(*e.length, g.length(), 0.01 * g.length());
}

}  // namespace
}  // namespace etde
