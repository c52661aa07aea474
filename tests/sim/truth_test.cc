// Ground truth in the definitions of docs/conventions.md: Δx to S_E and O_T at known stations,
// directions in the SCS, the pose β, the vertical-pipe SCS by parallel transport, odometer
// and IMU.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "etde/sim/pipeline_geometry.h"
#include "etde/sim/simulator.h"
#include "sim_test_util.h"

namespace etde::sim {
namespace {

using testing::NoWobble;
using testing::SmallCamera;

const FeatureTruth* Find(const FrameTruth& t, FeatureKind kind) {
  for (const FeatureTruth& f : t.features) {
    if (f.kind == kind) return &f;
  }
  return nullptr;
}

TEST(Truth, DistancesAtKnownStationsOnTheStraights) {
  Scenario s = testing::Prototype();
  NoWobble(s);
  const Simulator sim(s, SmallCamera(), 1);
  const double s_e = 6.0;
  const double o_t = 6.0 + 0.762 * DegToRad(90) + 6.0 + 0.381 - 0.2421;
  FrameTruth t;
  for (double station : {0.0, 2.5, 4.7, 5.99}) {
    sim.Truth(station, 0, t);
    const FeatureTruth* elbow = Find(t, FeatureKind::kElbow);
    ASSERT_NE(elbow, nullptr) << station;
    EXPECT_NEAR(elbow->distance_m, s_e - station, 1e-9);
    EXPECT_NEAR(elbow->theta, 0.0, 1e-9);
    EXPECT_DOUBLE_EQ(elbow->radius_m, 0.762);
    EXPECT_NEAR(elbow->length_m, 1.19695, 1e-5);     // §6.1: 1.196 m
    EXPECT_EQ(Find(t, FeatureKind::kTee), nullptr);  // beyond the elbow: not on this axis
    EXPECT_TRUE(t.in_straight);
  }
  for (double station : {8.0, 11.936, 13.3}) {
    sim.Truth(station, 0, t);
    const FeatureTruth* tee = Find(t, FeatureKind::kTee);
    ASSERT_NE(tee, nullptr) << station;
    EXPECT_NEAR(tee->distance_m, o_t - station, 1e-9);
    EXPECT_NEAR(tee->theta, 0.0, 1e-9);  // branch to the right
    EXPECT_DOUBLE_EQ(tee->radius_m, 0.2421);
    EXPECT_DOUBLE_EQ(tee->length_m, 2 * 0.2421);
    EXPECT_NEAR(tee->start_station_m, o_t, 1e-9);
  }
  // Inside the tee's l_T the camera is not "in a straight"; the tee is listed with Δx < 0.
  sim.Truth(o_t + 0.1, 0, t);
  EXPECT_FALSE(t.in_straight);
  ASSERT_NE(Find(t, FeatureKind::kTee), nullptr);
  EXPECT_NEAR(Find(t, FeatureKind::kTee)->distance_m, -0.1, 1e-9);
  // Past E_T but still on the tee piece: in the straight again, the tee no longer listed.
  sim.Truth(o_t + 2 * 0.2421 + 0.05, 0, t);
  EXPECT_EQ(t.segment_index, 3);
  EXPECT_TRUE(t.in_straight);
  EXPECT_EQ(Find(t, FeatureKind::kTee), nullptr);
  // In the elbow: that elbow, Δx = −(arc travelled).
  sim.Truth(6.5, 0, t);
  EXPECT_FALSE(t.in_straight);
  ASSERT_EQ(t.features.size(), 1u);
  EXPECT_NEAR(t.features[0].distance_m, -0.5, 1e-9);
}

TEST(Truth, DistanceIsAlongTheAxisFromTheCameraProjectionWithWobble) {
  Scenario s = testing::Prototype();  // default wobble on
  const Simulator sim(s, SmallCamera(), 1);
  FrameTruth t;
  for (double station : {3.0, 4.4, 5.2}) {
    sim.Truth(station, 0, t);
    const Simulator::WorldPose pose = sim.CameraPoseAt(station);
    // First straight: SCS = world; S_E at x = 6.
    EXPECT_NEAR(Find(t, FeatureKind::kElbow)->distance_m, 6.0 - pose.position.x(), 1e-12);
    EXPECT_NEAR(t.pose.dy, pose.position.y(), 1e-12);
    EXPECT_NEAR(t.pose.dz, pose.position.z(), 1e-12);
    // β's rotation reproduces the camera's rotation.
    EXPECT_LT((t.pose.Rotation() - pose.rotation).norm(), 1e-12);
  }
}

TEST(Truth, DirectionsAndPoseInTheScs) {
  for (double direction_deg : {0.0, 90.0, 180.0, -90.0, 45.0, -135.0}) {
    for (double roll_deg : {0.0, 90.0, 180.0, 270.0}) {
      Scenario s;
      s.segments = {Segment::Straight(4.0), Segment::Tee(0.2, DegToRad(direction_deg)),
                    Segment::Straight(4.0),
                    Segment::Elbow(0.762, DegToRad(90), DegToRad(direction_deg)),
                    Segment::Straight(4.0)};
      NoWobble(s);
      s.trajectory.roll = DegToRad(roll_deg);
      s.trajectory.dy_offset_m = 0.02;
      const Simulator sim(s, SmallCamera(), 1);
      FrameTruth t;
      sim.Truth(1.0, 0, t);
      EXPECT_NEAR(std::remainder(t.pose.roll - DegToRad(roll_deg), 2 * std::numbers::pi), 0.0,
                  1e-9);
      EXPECT_NEAR(t.pose.pitch, 0.0, 1e-12);
      EXPECT_NEAR(t.pose.yaw, 0.0, 1e-12);
      EXPECT_NEAR(t.pose.dy, 0.02, 1e-12);
      ASSERT_EQ(t.features.size(), 2u);  // tee, then the elbow at the run's end
      for (const FeatureTruth& f : t.features) {
        EXPECT_NEAR(std::remainder(f.theta - DegToRad(direction_deg), 2 * std::numbers::pi), 0.0,
                    1e-9);
      }
      EXPECT_EQ(t.features[0].kind, FeatureKind::kTee);
      EXPECT_NEAR(t.features[0].distance_m, 4.0 + 0.381 - 0.2 - 1.0, 1e-9);
      EXPECT_NEAR(t.features[1].distance_m, 4.0 + 0.762 + 4.0 - 1.0, 1e-9);
      // Gravity in the camera frame (noise off): world +Z seen from a rolled camera.
      Frame f;
      sim.Render(1.0, 0, f, t);
      const double roll = DegToRad(roll_deg);
      EXPECT_NEAR(f.meta.gravity.x(), 0.0, 1e-12);
      EXPECT_NEAR(f.meta.gravity.y(), std::sin(roll), 1e-12);
      EXPECT_NEAR(f.meta.gravity.z(), std::cos(roll), 1e-12);
    }
  }
}

TEST(Truth, AfterARightElbowTheNextStraightHasItsOwnScs) {
  Scenario s = testing::Prototype();
  NoWobble(s);
  const Simulator sim(s, SmallCamera(), 1);
  // Second straight: along world +Y; its SCS Y = Z × X = (0,0,1) × (0,1,0) = (−1, 0, 0).
  const PlacedSegment& second = sim.geometry().segments()[2];
  EXPECT_LT((second.scs.col(0) - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((second.scs.col(1) + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((second.scs.col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((second.start - Eigen::Vector3d(6.762, 0.762, 0.0)).norm(), 1e-12);
  FrameTruth t;
  sim.Truth(9.0, 0, t);
  EXPECT_NEAR(t.pose.roll, 0.0, 1e-12);  // the camera's roll is transported through the bend
  EXPECT_NEAR(t.pose.dy, 0.0, 1e-12);
}

TEST(Truth, VerticalPipeScsZIsTransportedThroughTheBend) {
  // Down elbow (θ = 90°): the next straight runs along gravity, where "Z toward gravity" is
  // undefined; Z is the first straight's Z (world +Z) rotated with the tangent: world −X.
  Scenario s;
  s.segments = {Segment::Straight(3.0), Segment::Elbow(0.762, DegToRad(90), DegToRad(90)),
                Segment::Straight(3.0), Segment::Tee(0.2, DegToRad(90)), Segment::Straight(2.0)};
  NoWobble(s);
  const Simulator sim(s, SmallCamera(), 1);
  const PlacedSegment& vertical = sim.geometry().segments()[2];
  EXPECT_LT((vertical.scs.col(0) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((vertical.scs.col(2) + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((vertical.scs.col(1) - Eigen::Vector3d::UnitY()).norm(), 1e-12);  // Z × X
  // The tee's branch at θ = 90° in that SCS points along world −X.
  const PlacedSegment& tee = sim.geometry().segments()[3];
  EXPECT_LT((tee.scs * tee.branch_axis + Eigen::Vector3d::UnitX()).norm(), 1e-12);
  FrameTruth t;
  sim.Truth(3.0 + 0.762 * DegToRad(90) + 1.0, 0, t);
  ASSERT_NE(Find(t, FeatureKind::kTee), nullptr);
  EXPECT_NEAR(Find(t, FeatureKind::kTee)->theta, DegToRad(90), 1e-9);
  EXPECT_NEAR(t.pose.roll, 0.0, 1e-9);  // no roll relative to the transported frame
}

TEST(Truth, OdometerScaleAndElbowWheelPath) {
  Scenario s = testing::Prototype();
  NoWobble(s);
  s.odometer.scale_error = 0.01;
  s.odometer.elbow_path = true;
  s.odometer.wheel_angle = DegToRad(0.0);  // wheel on the camera's right: the bend's inside
  const Simulator sim(s, SmallCamera(), 1);
  FrameTruth t;
  sim.Truth(4.0, 0, t);
  EXPECT_NEAR(t.odometer_m, 1.01 * 4.0, 1e-12);
  // Through the whole elbow the wheel rolls the arc of radius R − r.
  const double l_e = 0.762 * DegToRad(90);
  sim.Truth(6.0 + l_e + 1.0, 0, t);
  EXPECT_NEAR(t.odometer_m, 1.01 * (6.0 + (0.762 - 0.2421) * DegToRad(90) + 1.0), 1e-9);
  EXPECT_NEAR(t.station_m, 6.0 + l_e + 1.0, 1e-12);
}

TEST(Truth, FramesOfARun) {
  const Scenario s = testing::Prototype();
  const Simulator sim(s, SmallCamera(), 1);
  EXPECT_NEAR(sim.run_length_m(), 6 + 0.762 * DegToRad(90) + 6 + 0.762 + 6, 1e-12);
  // 0.5 m/s at 10 Hz: 5 cm per frame.
  EXPECT_EQ(sim.FrameCount(10.0, 0.0, 1.0), 21u);
  EXPECT_NEAR(sim.StationOfFrame(7, 10.0, 2.0), 2.35, 1e-12);
}

}  // namespace
}  // namespace etde::sim
