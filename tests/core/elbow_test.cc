// EDE on closed-form ray-cast elbows (tests/support/feature_clouds.h): the noise-free torus must
// come out within 1 % (R_E, Δx_E, l_E) and 0.5° (θ_E); parameters the frame cannot support must
// be unknown. Work items are built from the SCS cloud directly (no pose estimator).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "etde/elbow_direction.h"
#include "etde/elbow_estimator.h"
#include "etde/elbow_tangent.h"
#include "support/feature_clouds.h"

namespace etde {
namespace {

using test::ElbowGeometry;

constexpr double kPi = std::numbers::pi;

double AngleDiff(double a, double b) {
  return std::remainder(a - b, 2.0 * kPi);
}

struct Rendered {
  ElbowWorkItem elbow;
  TeeWorkItem tee;
};

// Full-resolution 640×480 frame of the elbow, camera on the axis (SCS = camera frame).
Rendered Render(const ElbowGeometry& g, const Params& params) {
  Frame frame;
  test::RenderScene(test::MakeElbowScene(g), params.camera, test::AxisPose(g.pipe_radius), frame);
  Rendered r;
  test::MakeWorkItems(frame, test::CircularSection(g.pipe_radius), params, r.elbow, r.tee);
  return r;
}

void Report(const char* name, const ElbowGeometry& g, const ElbowEstimate& e) {
  auto rel = [](const std::optional<double>& v, double truth) {
    return v ? 100.0 * (*v - truth) / truth : NAN;
  };
  std::printf(
      "[elbow %s] theta err %.3f deg | R_E err %.3f %% | dx_E err %.3f %% (%.2f mm) | l_E err %.3f "
      "%%\n",
      name, e.theta ? RadToDeg(AngleDiff(*e.theta, g.theta)) : NAN, rel(e.radius, g.bend_radius),
      rel(e.distance, g.start_x), e.distance ? 1e3 * (*e.distance - g.start_x) : NAN,
      rel(e.length, g.length()));
}

void ExpectAllWithinTolerance(const ElbowGeometry& g, const ElbowEstimate& e) {
  ASSERT_TRUE(e.detected);
  ASSERT_TRUE(e.theta);
  EXPECT_LT(std::abs(RadToDeg(AngleDiff(*e.theta, g.theta))), 0.5);
  ASSERT_TRUE(e.radius);
  EXPECT_NEAR(*e.radius, g.bend_radius, 0.01 * g.bend_radius);
  ASSERT_TRUE(e.distance);
  EXPECT_NEAR(*e.distance, g.start_x, 0.01 * g.start_x);
  ASSERT_TRUE(e.length);
  EXPECT_NEAR(*e.length, g.length(), 0.01 * g.length());
}

Params FullResolution() {
  Params p;
  p.point_skip = 1;
  return p;
}

TEST(ElbowEstimator, LongRadius90DegreesToTheRight) {
  // 1.5D, 90°, θ = 0. From the straight pipe the camera sees past S_E only through the
  // aperture of slope r_E / x_SE, so the following straight's extrados (u ≥ R_E) of a 90° bend
  // is hidden: the length is unknown, everything else within tolerance.
  ElbowGeometry g;
  g.start_x = 0.95;
  const Params p = FullResolution();
  Rendered r = Render(g, p);
  ElbowEstimator ede(p);
  const ElbowEstimate& e = ede.Process(r.elbow);
  Report("1.5D 90deg theta 0", g, e);
  ASSERT_TRUE(e.detected);
  ASSERT_TRUE(e.theta);
  EXPECT_LT(std::abs(RadToDeg(AngleDiff(*e.theta, g.theta))), 0.5);
  ASSERT_TRUE(e.radius);
  EXPECT_NEAR(*e.radius, g.bend_radius, 0.01 * g.bend_radius);
  ASSERT_TRUE(e.distance);
  EXPECT_NEAR(*e.distance, g.start_x, 0.01 * g.start_x);
  EXPECT_FALSE(e.length) << "the following straight of a 90° bend is not visible";
}

TEST(ElbowEstimator, LongRadius45DegreesObliqueDirection) {
  ElbowGeometry g;
  g.bend_angle = kPi / 4.0;
  g.theta = DegToRad(37.0);
  g.start_x = 1.0;
  const Params p = FullResolution();
  Rendered r = Render(g, p);
  ElbowEstimator ede(p);
  const ElbowEstimate& e = ede.Process(r.elbow);
  Report("1.5D 45deg theta 37", g, e);
  ExpectAllWithinTolerance(g, e);
}

TEST(ElbowEstimator, ShortRadius60DegreesUpward) {
  // 1D (γ = 47°: the bend must exceed γ for T_E to lie on the torus), 60°, toward −Z (up).
  ElbowGeometry g;
  g.bend_radius = 0.508;
  g.theta = DegToRad(-90.0);
  g.start_x = 1.1;
  g.bend_angle = DegToRad(60.0);
  const Params p = FullResolution();
  Rendered r = Render(g, p);
  ElbowEstimator ede(p);
  const ElbowEstimate& e = ede.Process(r.elbow);
  Report("1D 60deg theta -90", g, e);
  ExpectAllWithinTolerance(g, e);
}

TEST(ElbowEstimator, DirectionAcrossTheWrapAndLengthOutOfView) {
  // 3D bend toward the left, just short of ±180°: θ must not average to ~0 across the wrap.
  // The following straight starts beyond the ETDE band, so l_E is unknown.
  ElbowGeometry g;
  g.bend_radius = 1.524;
  g.bend_angle = kPi / 4.0;
  g.theta = DegToRad(178.0);
  g.start_x = 0.9;
  const Params p = FullResolution();
  Rendered r = Render(g, p);
  ElbowEstimator ede(p);
  const ElbowEstimate& e = ede.Process(r.elbow);
  Report("3D 45deg theta 178", g, e);
  ASSERT_TRUE(e.detected);
  ASSERT_TRUE(e.theta);
  EXPECT_LT(std::abs(RadToDeg(AngleDiff(*e.theta, g.theta))), 0.5);
  ASSERT_TRUE(e.radius);
  EXPECT_NEAR(*e.radius, g.bend_radius, 0.01 * g.bend_radius);
  ASSERT_TRUE(e.distance);
  EXPECT_NEAR(*e.distance, g.start_x, 0.01 * g.start_x);
  EXPECT_FALSE(e.length) << "the following straight is not in the ETDE band";
}

TEST(ElbowEstimator, EarlyDetectionRadiusUnknownUntilTheTangentPointIsInView) {
  // S_E 1.5 m ahead: the extrados enters the band (detected, direction known) but crosses the
  // axis at x_T = 2.15 m, beyond the band's 2.0 m: the tangent would be extrapolated, so R_E,
  // Δx_E and l_E are unknown.
  ElbowGeometry g;
  g.start_x = 1.5;
  g.theta = DegToRad(60.0);
  const Params p = FullResolution();
  Rendered r = Render(g, p);
  ElbowEstimator ede(p);
  const ElbowEstimate& e = ede.Process(r.elbow);
  Report("1.5D 90deg far", g, e);
  ASSERT_TRUE(e.detected);
  ASSERT_TRUE(e.theta);
  EXPECT_LT(std::abs(RadToDeg(AngleDiff(*e.theta, g.theta))), 0.5);
  EXPECT_FALSE(e.radius);
  EXPECT_FALSE(e.distance);
  EXPECT_FALSE(e.length);

  // The paper's plain centroid points away from the bend at this distance (elbow_direction.h):
  // the bend side of the ring is hidden behind the intrados corner.
  Params centroid = p;
  centroid.elbow.direction_feature = DirectionFeature::kCentroid;
  ElbowDirectionEstimator paper(centroid);
  const std::optional<double> flipped =
      paper.Estimate(r.elbow.points, EllipticWall(r.elbow.header.pipe));
  ASSERT_TRUE(flipped);
  EXPECT_GT(std::abs(RadToDeg(AngleDiff(*flipped, g.theta))), 90.0);
}

TEST(ElbowEstimator, AtDefaultPointSkipping) {
  // N_p = 8 (Table 4): still within 1 % / 0.5° on the noise-free torus.
  ElbowGeometry g;
  g.start_x = 1.0;
  g.bend_angle = kPi / 4.0;
  g.theta = DegToRad(-20.0);
  Params p;
  Rendered r = Render(g, p);
  ElbowEstimator ede(p);
  const ElbowEstimate& e = ede.Process(r.elbow);
  Report("1.5D 45deg theta -20 N_p=8", g, e);
  ExpectAllWithinTolerance(g, e);
}

TEST(ElbowEstimator, StraightPipeIsNotAnElbowAndUntrustedPoseReportsNothing) {
  ElbowGeometry g;
  g.start_x = 30.0;  // the elbow is far beyond the view: a straight pipe
  const Params p = FullResolution();
  Rendered r = Render(g, p);
  ElbowEstimator ede(p);
  const ElbowEstimate& straight = ede.Process(r.elbow);
  EXPECT_FALSE(straight.detected);
  EXPECT_EQ(straight.coverage.inner_occupied, 0);
  EXPECT_FALSE(straight.theta);

  ElbowGeometry elbow;
  elbow.start_x = 1.0;
  Rendered re = Render(elbow, p);
  re.elbow.header.pose_ok = false;
  const ElbowEstimate& e = ede.Process(re.elbow);
  EXPECT_FALSE(e.detected);
  EXPECT_FALSE(e.theta || e.radius || e.distance || e.length);
}

TEST(ElbowDirection, LineOfCentresIgnoresAnAxisOffsetAcrossTheWrap) {
  // §4.3.1 with an imperfect pose: X-band centres c_i = a + s_i u(θ_E), the true shifts
  // s_i = 1, 3, 6 cm toward the bend at θ_E = −178° (across the ±180° wrap) plus a common
  // axis offset a = 6 mm perpendicular to the bend plane (elbow_direction.cc). The direction
  // of the line of centres is θ_E exactly; the paper's weighted mean angle of the c_i,
  // atan2(Σ z_i, Σ y_i), is pulled several degrees toward a.
  Params p;
  p.elbow.min_points_per_band = 1;
  ScsCloud cloud(64);
  const double r = 0.25;
  auto ring_point = [&](double x, double cy, double cz, double angle) {
    // A point of a ring of radius 0.15 around (cy, cz) at `angle`, well inside the wall.
    cloud.Push({static_cast<float>(x), static_cast<float>(cy + 0.15 * std::cos(angle)),
                static_cast<float>(cz + 0.15 * std::sin(angle)), 1.0f});
  };
  const double theta_e = DegToRad(-178.0);
  const double ay = 0.006 * std::cos(theta_e + kPi / 2.0),
               az = 0.006 * std::sin(theta_e + kPi / 2.0);
  const double xs[] = {1.25, 1.45, 1.65}, shifts[] = {0.01, 0.03, 0.06};
  double sum_y = 0.0, sum_z = 0.0;
  for (int b = 0; b < 3; ++b) {
    const double cy = ay + shifts[b] * std::cos(theta_e), cz = az + shifts[b] * std::sin(theta_e);
    sum_y += cy;
    sum_z += cz;
    for (int k = 0; k < 8; ++k) ring_point(xs[b], cy, cz, k * kPi / 4.0);
  }
  ElbowDirectionEstimator dir(p);
  const std::optional<double> theta = dir.Estimate(cloud, EllipticWall(test::CircularSection(r)));
  ASSERT_TRUE(theta);
  EXPECT_EQ(dir.bands_used(), 3);
  EXPECT_LT(std::abs(RadToDeg(AngleDiff(*theta, theta_e))), 0.05);
  // The paper's mean of the same centres (independent closed form) is off by > 5°.
  EXPECT_GT(std::abs(RadToDeg(AngleDiff(std::atan2(sum_z, sum_y), theta_e))), 5.0);
}

TEST(ElbowDirection, SingleBandFallsBackToItsCentreAngle) {
  // One X-band: no line to fit; θ_E is the angle of its centre (the paper's mean of one band).
  Params p;
  p.elbow.min_points_per_band = 1;
  ScsCloud cloud(16);
  const double a = DegToRad(179.0);
  for (int k = 0; k < 8; ++k)
    cloud.Push({1.35f, static_cast<float>(0.04 * std::cos(a) + 0.15 * std::cos(k * kPi / 4.0)),
                static_cast<float>(0.04 * std::sin(a) + 0.15 * std::sin(k * kPi / 4.0)), 1.0f});
  ElbowDirectionEstimator dir(p);
  const std::optional<double> theta =
      dir.Estimate(cloud, EllipticWall(test::CircularSection(0.25)));
  ASSERT_TRUE(theta);
  EXPECT_EQ(dir.bands_used(), 1);
  EXPECT_LT(std::abs(RadToDeg(AngleDiff(*theta, a))), 0.05);
}

}  // namespace
}  // namespace etde
