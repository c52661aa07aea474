// Pose estimation (§4.1): the cylinder geometry helpers, the fit's analytic derivatives, recovery
// of known poses from the closed-form ray cast (independent expectation), roll from gravity, and
// every failure reason.
#include "etde/pose_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "etde/pose_estimator.h"
#include "support/pipe_raycast.h"

namespace etde {
namespace {

constexpr double kD = 0.4842;  // 20-inch pipe, r_E 242.1 mm (Table 4)

double WrapDeg(double rad) {
  double d = std::remainder(RadToDeg(rad), 360.0);
  return d;
}

PipePose RandomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PipePose p;
  const double ovality = 0.005 * (u(rng) + 1.0);  // 0 … 1 %
  p.d_max = kD * (1.0 + 0.5 * ovality);
  p.d_min = p.d_max * (1.0 - ovality);
  p.ovality_angle = 0.5 * std::numbers::pi * u(rng);
  p.roll = std::numbers::pi * u(rng);
  p.pitch = DegToRad(3.0) * u(rng);
  p.yaw = DegToRad(3.0) * u(rng);
  p.dy = 0.03 * u(rng);
  p.dz = 0.03 * u(rng);
  return p;
}

TEST(PoseGeometry, EllipseConicRoundTrip) {
  for (double psi : {-1.2, -0.3, 0.0, 0.4, 1.5}) {
    double a = 0, b = 0, p = 0;
    EllipseAxes(EllipseConic(0.25, 0.24, psi), a, b, p);
    EXPECT_NEAR(a, 0.25, 1e-12);
    EXPECT_NEAR(b, 0.24, 1e-12);
    EXPECT_NEAR(std::remainder(p - psi, std::numbers::pi), 0.0, 1e-9);
  }
  double a = 0, b = 0, p = 1;
  EllipseAxes(EllipseConic(0.25, 0.25, 0.7), a, b, p);
  EXPECT_NEAR(a, 0.25, 1e-12);
  EXPECT_EQ(p, 0.0);  // a circle has no orientation: reported as 0
}

TEST(PoseGeometry, PoseCylinderRoundTripAndRayRange) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 50; ++k) {
    const PipePose truth = RandomPose(rng);
    const PipePose back = PoseFromCylinder(CylinderFromPose(truth));
    EXPECT_NEAR(back.d_max, truth.d_max, 1e-12);
    EXPECT_NEAR(back.d_min, truth.d_min, 1e-12);
    EXPECT_NEAR(back.roll, truth.roll, 1e-12);
    EXPECT_NEAR(back.pitch, truth.pitch, 1e-12);
    EXPECT_NEAR(back.yaw, truth.yaw, 1e-12);
    EXPECT_NEAR(back.dy, truth.dy, 1e-15);
    EXPECT_NEAR(std::remainder(back.ovality_angle - truth.ovality_angle, std::numbers::pi), 0,
                1e-9);
    // The model's ray range agrees with the independent closed form of the test support.
    const Eigen::Vector3d dir =
        Eigen::Vector3d(1.0, 0.3 * std::sin(k), 0.3 * std::cos(k)).normalized();
    EXPECT_NEAR(RayCylinderRange(CylinderFromPose(truth), dir), test::StraightPipeRange(truth, dir),
                1e-12);
    // And a point on the wall has zero residual of either kind.
    const Eigen::Vector3d wall = dir * test::StraightPipeRange(truth, dir);
    EXPECT_NEAR(PointResidual(CylinderFromPose(truth), PoseResidual::kAlongRay, wall), 0, 1e-12);
    EXPECT_NEAR(PointResidual(CylinderFromPose(truth), PoseResidual::kCanonical, wall), 0, 1e-12);
  }
}

// The model at parameters x about `base`, built from PointResidualJacobian's documentation.
EllipticCylinder Perturbed(const EllipticCylinder& base, const std::array<double, 7>& x) {
  EllipticCylinder m;
  m.rotation = (Eigen::AngleAxisd(x[4], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(x[3], Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               base.rotation;
  m.offset = {x[5], x[6]};
  const double q0 = 1.0 / (x[0] * x[0]);
  m.conic << q0 * (1.0 + x[1]), q0 * x[2], q0 * x[2], q0 * (1.0 - x[1]);
  return m;
}

TEST(PoseGeometry, ResidualJacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (PoseResidual kind : {PoseResidual::kAlongRay, PoseResidual::kCanonical}) {
    for (int trial = 0; trial < 40; ++trial) {
      const PipePose pose = RandomPose(rng);
      const EllipticCylinder model = CylinderFromPose(pose);
      // The model's parameters: r0 from the conic's mean, k1, k2 its ovality, no tilt.
      const double q0 = 0.5 * (model.conic(0, 0) + model.conic(1, 1));
      const std::array<double, 7> x0{1.0 / std::sqrt(q0),
                                     (model.conic(0, 0) - model.conic(1, 1)) / (2.0 * q0),
                                     model.conic(0, 1) / q0,
                                     0.0,
                                     0.0,
                                     model.offset.x(),
                                     model.offset.y()};
      // A point near the wall in the pose bands, off it by a few mm (noise).
      const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.45 * u(rng), 0.45 * u(rng)).normalized();
      const double range = test::StraightPipeRange(pose, dir);
      if (!std::isfinite(range)) continue;
      const Eigen::Vector3d p = (range + 0.005 * u(rng)) * dir;
      const std::array<double, 7> jacobian = PointResidualJacobian(model, kind, p);
      for (int j = 0; j < 7; ++j) {
        const double h = j == 0 ? 1e-6 : 1e-7;
        std::array<double, 7> plus = x0, minus = x0;
        plus[j] += h;
        minus[j] -= h;
        const double numeric = (PointResidual(Perturbed(model, plus), kind, p) -
                                PointResidual(Perturbed(model, minus), kind, p)) /
                               (2.0 * h);
        EXPECT_NEAR(jacobian[j], numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
            << kPoseResidualNames[int(kind)] << " parameter " << j << " trial " << trial;
      }
    }
  }
}

TEST(PoseGeometry, ResidualJacobianMatchesAutoDiff) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (PoseResidual kind : {PoseResidual::kAlongRay, PoseResidual::kCanonical}) {
    for (int trial = 0; trial < 40; ++trial) {
      const PipePose pose = RandomPose(rng);
      const EllipticCylinder model = CylinderFromPose(pose);
      const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.45 * u(rng), 0.45 * u(rng)).normalized();
      const double range = test::StraightPipeRange(pose, dir);
      if (!std::isfinite(range)) continue;
      const Eigen::Vector3d p = (range + 0.005 * u(rng)) * dir;
      const std::array<double, 7> analytic = PointResidualJacobian(model, kind, p);
      const std::array<double, 7> autodiff = PointResidualJacobianAutoDiff(model, kind, p);
      for (int j = 0; j < 7; ++j) {
        EXPECT_NEAR(analytic[j], autodiff[j], 1e-9 * std::max(1.0, std::abs(autodiff[j])))
            << kPoseResidualNames[int(kind)] << " parameter " << j << " trial " << trial;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 60);
}

TEST(PoseGeometry, AlignRollPutsZAlongGravity) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 20; ++k) {
    const PipePose truth = RandomPose(rng);
    EllipticCylinder geometric = CylinderFromPose(truth);
    // Spoil the roll gauge, then recover it from gravity (SCS Z in the camera frame).
    EllipticCylinder spun = geometric;
    Eigen::Matrix3d rx =
        Eigen::AngleAxisd(0.3 * k + 0.1, Eigen::Vector3d::UnitX()).toRotationMatrix();
    spun.rotation = rx * geometric.rotation;
    spun.offset = rx.bottomRightCorner<2, 2>() * geometric.offset;
    spun.conic =
        rx.bottomRightCorner<2, 2>() * geometric.conic * rx.bottomRightCorner<2, 2>().transpose();
    const Eigen::Vector3d gravity = truth.Rotation().transpose() * Eigen::Vector3d::UnitZ();
    EllipticCylinder aligned;
    ASSERT_TRUE(AlignRollTo(spun, gravity, 0.1, aligned));
    const PipePose back = PoseFromCylinder(aligned);
    EXPECT_NEAR(std::remainder(back.roll - truth.roll, 2 * std::numbers::pi), 0.0, 1e-9);
    EXPECT_NEAR(back.dy, truth.dy, 1e-12);
    EXPECT_NEAR(back.dz, truth.dz, 1e-12);
  }
  EllipticCylinder out;
  EXPECT_FALSE(AlignRollTo(EllipticCylinder{}, Eigen::Vector3d::UnitX(), 0.1, out));
}

struct Errors {
  std::vector<double> d_max, d_min, roll, pitch, yaw, dy, dz;
};

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5))];
}

// Known poses with the default noise, fixed seed: the accuracy bounds.
TEST(PoseEstimator, RecoversKnownPosesWithinBounds) {
  Params params;
  PipePoseEstimator estimator(params);
  std::mt19937_64 rng(42);
  Frame frame;
  Errors e;
  int failures = 0;
  for (int k = 0; k < 40; ++k) {
    const PipePose truth = RandomPose(rng);
    test::RenderStraightPipe(params.camera, truth, test::RaycastNoise::Default(), 1000 + k, frame);
    estimator.Reset();  // each pose on its own: the cold start must reach the bounds too
    const PoseResult& r = estimator.Estimate(frame);
    if (!r.ok()) {
      ++failures;
      continue;
    }
    e.d_max.push_back(std::abs(r.pose.d_max - truth.d_max));
    e.d_min.push_back(std::abs(r.pose.d_min - truth.d_min));
    e.roll.push_back(std::abs(WrapDeg(r.pose.roll - truth.roll)));
    e.pitch.push_back(std::abs(RadToDeg(r.pose.pitch - truth.pitch)));
    e.yaw.push_back(std::abs(RadToDeg(r.pose.yaw - truth.yaw)));
    e.dy.push_back(std::abs(r.pose.dy - truth.dy));
    e.dz.push_back(std::abs(r.pose.dz - truth.dz));
  }
  EXPECT_EQ(failures, 0);
  ASSERT_FALSE(e.d_max.empty());
  EXPECT_LE(Percentile(e.d_max, 0.5), 0.001);
  EXPECT_LE(Percentile(e.d_min, 0.5), 0.001);
  EXPECT_LE(Percentile(e.d_max, 0.95), 0.003);
  EXPECT_LE(Percentile(e.d_min, 0.95), 0.003);
  EXPECT_LE(Percentile(e.pitch, 0.95), 0.3);
  EXPECT_LE(Percentile(e.yaw, 0.95), 0.3);
  EXPECT_LE(Percentile(e.roll, 0.95), 0.5);
  EXPECT_LE(Percentile(e.dy, 0.95), 0.003);
  EXPECT_LE(Percentile(e.dz, 0.95), 0.003);
}

TEST(PoseEstimator, NoiseFreeIsExactForBothResiduals) {
  for (PoseResidual kind : {PoseResidual::kAlongRay, PoseResidual::kCanonical}) {
    Params params;
    params.pose.residual = kind;
    PipePoseEstimator estimator(params);
    std::mt19937_64 rng(3);
    Frame frame;
    for (int k = 0; k < 5; ++k) {
      const PipePose truth = RandomPose(rng);
      test::RenderStraightPipe(params.camera, truth, {}, k, frame);
      const PoseResult& r = estimator.Estimate(frame);
      ASSERT_TRUE(r.ok()) << ToString(r.status);
      // float32 points: ~1e-7 relative.
      EXPECT_NEAR(r.pose.d_max, truth.d_max, 2e-5);
      EXPECT_NEAR(r.pose.d_min, truth.d_min, 2e-5);
      EXPECT_NEAR(WrapDeg(r.pose.roll - truth.roll), 0.0, 0.01);
      EXPECT_NEAR(RadToDeg(r.pose.pitch - truth.pitch), 0.0, 0.005);
      EXPECT_NEAR(RadToDeg(r.pose.yaw - truth.yaw), 0.0, 0.005);
      EXPECT_NEAR(r.pose.dy, truth.dy, 2e-5);
      EXPECT_NEAR(r.pose.dz, truth.dz, 2e-5);
      // Every cell, or at least the budget rule's 3/4 of each band; noise-free: all inliers.
      EXPECT_GE(r.num_sampled, 3 * params.pose.num_points / 4);
      EXPECT_EQ(r.num_inliers, r.num_sampled);
    }
  }
}

TEST(PoseEstimator, RobustToAMinorityOfWrongPoints) {
  Params params;
  PipePoseEstimator estimator(params);
  std::mt19937_64 rng(8);
  Frame frame;
  test::RaycastNoise noise = test::RaycastNoise::Default();
  // 15 % of all points pulled toward the lens by 5–50 %. Where the field of view cuts a band
  // (camera off axis), such points can outnumber the wall in those cells: the fit must then
  // refuse (a failure status), never return wrong numbers; elsewhere it must hold the bounds.
  noise.flying_fraction = 0.15;
  int ok = 0;
  for (int k = 0; k < 10; ++k) {
    const PipePose truth = RandomPose(rng);
    test::RenderStraightPipe(params.camera, truth, noise, 77 + k, frame);
    estimator.Reset();
    const PoseResult& r = estimator.Estimate(frame);
    if (!r.ok()) {
      EXPECT_EQ(r.status, PoseStatus::kTooManyOutliers) << k;
      continue;
    }
    ++ok;
    EXPECT_LT(r.num_inliers, r.num_sampled);  // the wrong points were found and dropped
    EXPECT_NEAR(r.pose.d_max, truth.d_max, 0.004) << k;
    EXPECT_NEAR(r.pose.d_min, truth.d_min, 0.004) << k;
    EXPECT_NEAR(RadToDeg(r.pose.pitch - truth.pitch), 0.0, 0.4) << k;
    EXPECT_NEAR(RadToDeg(r.pose.yaw - truth.yaw), 0.0, 0.4) << k;
    EXPECT_NEAR(r.pose.dy, truth.dy, 0.004) << k;
    EXPECT_NEAR(r.pose.dz, truth.dz, 0.004) << k;
  }
  EXPECT_GE(ok, 8);
}

TEST(PoseEstimator, WarmStartFollowsASequence) {
  Params params;
  PipePoseEstimator estimator(params);
  Frame frame;
  PipePose truth;
  truth.d_max = kD * 1.004;
  truth.d_min = kD * 0.996;
  truth.ovality_angle = 0.3;
  for (int k = 0; k < 20; ++k) {
    truth.roll = DegToRad(170.0 + 1.0 * k);  // crosses ±180°: roll must stay continuous
    truth.pitch = DegToRad(2.0 * std::sin(0.3 * k));
    truth.yaw = DegToRad(2.0 * std::cos(0.2 * k));
    truth.dy = 0.02 * std::sin(0.1 * k);
    truth.dz = -0.02 * std::cos(0.1 * k);
    test::RenderStraightPipe(params.camera, truth, test::RaycastNoise::Default(), 500 + k, frame);
    const PoseResult& r = estimator.Estimate(frame);
    ASSERT_TRUE(r.ok()) << k << " " << ToString(r.status);
    EXPECT_NEAR(WrapDeg(r.pose.roll - truth.roll), 0.0, 0.5) << k;
    EXPECT_NEAR(r.pose.d_max, truth.d_max, 0.003) << k;
  }
}

TEST(PoseEstimator, FailureTooFewPoints) {
  Params params;
  PipePoseEstimator estimator(params);
  Frame frame;
  PipePose truth;
  truth.d_max = truth.d_min = kD;
  test::RaycastNoise noise;
  noise.dropout_fraction = 0.9995;  // ~150 valid points in the whole frame: bands nearly empty
  test::RenderStraightPipe(params.camera, truth, noise, 4, frame);
  const PoseResult& r = estimator.Estimate(frame);
  EXPECT_EQ(r.status, PoseStatus::kTooFewPoints);
  EXPECT_EQ(r.pose.d_max, 0.0);  // no numbers on failure
  Frame empty;
  EXPECT_EQ(estimator.Estimate(empty).status, PoseStatus::kTooFewPoints);
}

TEST(PoseEstimator, FailureNoConvergence) {
  Params params;
  params.pose.max_iterations = 1;  // LM is given no iteration to converge in
  PipePoseEstimator estimator(params);
  Frame frame;
  std::mt19937_64 rng(5);
  test::RenderStraightPipe(params.camera, RandomPose(rng), test::RaycastNoise::Default(), 5, frame);
  EXPECT_EQ(estimator.Estimate(frame).status, PoseStatus::kNoConvergence);
}

TEST(PoseEstimator, FailureImplausibleDiameter) {
  Frame frame;
  std::mt19937_64 rng(6);
  const PipePose truth = RandomPose(rng);
  {
    Params params;
    params.pose.min_diameter_m = 0.6;  // the 0.484 m pipe is now "too small"
    params.pose.max_diameter_m = 1.0;
    PipePoseEstimator estimator(params);
    test::RenderStraightPipe(params.camera, truth, test::RaycastNoise::Default(), 6, frame);
    EXPECT_EQ(estimator.Estimate(frame).status, PoseStatus::kImplausibleDiameter);
  }
  {
    Params params;
    params.pose.max_ovality = 0.01;
    PipePoseEstimator estimator(params);
    PipePose oval = truth;
    oval.d_min = 0.95 * oval.d_max;  // 5 % ovality
    test::RenderStraightPipe(params.camera, oval, test::RaycastNoise::Default(), 6, frame);
    EXPECT_EQ(estimator.Estimate(frame).status, PoseStatus::kImplausibleDiameter);
  }
}

TEST(PoseEstimator, FailureTooManyOutliers) {
  Params params;
  params.pose.min_inliers = 60;  // of 64
  PipePoseEstimator estimator(params);
  Frame frame;
  std::mt19937_64 rng(7);
  test::RaycastNoise noise = test::RaycastNoise::Default();
  noise.flying_fraction = 0.3;
  test::RenderStraightPipe(params.camera, RandomPose(rng), noise, 7, frame);
  EXPECT_EQ(estimator.Estimate(frame).status, PoseStatus::kTooManyOutliers);
}

TEST(PoseEstimator, FailureNoGravityUnlessThereIsAPreviousFrame) {
  Params params;
  PipePoseEstimator estimator(params);
  Frame frame;
  std::mt19937_64 rng(9);
  const PipePose truth = RandomPose(rng);
  test::RenderStraightPipe(params.camera, truth, test::RaycastNoise::Default(), 9, frame);
  const Eigen::Vector3d gravity = frame.meta.gravity;
  // Gravity along the pipe axis (a vertical pipe): roll is unobservable.
  frame.meta.gravity = truth.Rotation().transpose() * Eigen::Vector3d::UnitX();
  EXPECT_EQ(estimator.Estimate(frame).status, PoseStatus::kNoGravity);
  frame.meta.gravity = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(estimator.Estimate(frame).status, PoseStatus::kNoGravity);
  // With a trusted previous frame, roll continues from it.
  frame.meta.gravity = gravity;
  ASSERT_TRUE(estimator.Estimate(frame).ok());
  const double roll = estimator.Estimate(frame).pose.roll;
  frame.meta.gravity = truth.Rotation().transpose() * Eigen::Vector3d::UnitX();
  const PoseResult& r = estimator.Estimate(frame);
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  EXPECT_NEAR(WrapDeg(r.pose.roll - roll), 0.0, 0.2);
}

}  // namespace
}  // namespace etde
