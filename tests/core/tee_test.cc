// TDE on closed-form ray-cast tees (tests/support/feature_clouds.h): noise-free tees must come
// out within 1 % (r_B, Δx_T, l_T) and 0.5° (θ_T); plus the circumcircle of a known triangle.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include "etde/branch_fit.h"
#include "etde/circumcircle.h"
#include "etde/tee_estimator.h"
#include "support/feature_clouds.h"

namespace etde {
namespace {

using test::TeeGeometry;

double AngleDiff(double a, double b) {
  return std::remainder(a - b, 2.0 * std::numbers::pi);
}

TeeWorkItem Render(const TeeGeometry& g, const Params& params, double range_sigma_m = 0.0,
                   std::uint64_t seed = 1) {
  Frame frame;
  test::RenderScene(test::MakeTeeScene(g), params.camera, test::AxisPose(g.main_radius), frame,
                    range_sigma_m, seed);
  ElbowWorkItem elbow;
  TeeWorkItem tee;
  test::MakeWorkItems(frame, test::CircularSection(g.main_radius), params, elbow, tee);
  return tee;
}

void Report(const char* name, const TeeGeometry& g, const TeeEstimate& e) {
  auto rel = [](const std::optional<double>& v, double truth) {
    return v ? 100.0 * (*v - truth) / truth : NAN;
  };
  std::printf(
      "[tee %s] theta err %.3f deg | r_B err %.3f %% | dx_T err %.3f %% (%.2f mm) | l_T err %.3f "
      "%%\n",
      name, e.theta ? RadToDeg(AngleDiff(*e.theta, g.theta)) : NAN, rel(e.radius, g.branch_radius),
      rel(e.distance, g.start_x), e.distance ? 1e3 * (*e.distance - g.start_x) : NAN,
      rel(e.length, 2.0 * g.branch_radius));
}

void ExpectAllWithinTolerance(const TeeGeometry& g, const TeeEstimate& e) {
  ASSERT_TRUE(e.detected);
  ASSERT_TRUE(e.theta);
  EXPECT_LT(std::abs(RadToDeg(AngleDiff(*e.theta, g.theta))), 0.5);
  ASSERT_TRUE(e.radius);
  EXPECT_NEAR(*e.radius, g.branch_radius, 0.01 * g.branch_radius);
  ASSERT_TRUE(e.distance);
  EXPECT_NEAR(*e.distance, g.start_x, 0.01 * g.start_x);
  ASSERT_TRUE(e.length);
  EXPECT_NEAR(*e.length, 2.0 * g.branch_radius, 0.02 * g.branch_radius);
}

Params FullResolution() {
  Params p;
  p.point_skip = 1;
  return p;
}

TEST(TeeEstimator, EqualTeeToTheRight) {
  TeeGeometry g;
  g.start_x = 1.3;
  const Params p = FullResolution();
  TeeEstimator tde(p);
  const TeeEstimate& e = tde.Process(Render(g, p));
  Report("equal theta 0", g, e);
  ExpectAllWithinTolerance(g, e);
}

TEST(TeeEstimator, ReducingTeeObliqueDirection) {
  TeeGeometry g;
  g.branch_radius = 0.15;
  g.theta = DegToRad(120.0);
  g.start_x = 1.45;
  const Params p = FullResolution();
  TeeEstimator tde(p);
  const TeeEstimate& e = tde.Process(Render(g, p));
  Report("reducing theta 120", g, e);
  ExpectAllWithinTolerance(g, e);
}

TEST(TeeEstimator, BranchAtTheWrap) {
  TeeGeometry g;
  g.theta = DegToRad(-178.0);
  g.start_x = 1.35;
  const Params p = FullResolution();
  TeeEstimator tde(p);
  const TeeEstimate& e = tde.Process(Render(g, p));
  Report("equal theta -178", g, e);
  ExpectAllWithinTolerance(g, e);
}

TEST(TeeEstimator, FarWallBeyondTheBand) {
  // O_T 1.55 m ahead: the middle of the branch's far wall (x = 2.03 m) is beyond the 2.0 m band
  // end; only the branch's two flanks are seen. Detected, but the parameters are unknown.
  TeeGeometry g;
  g.start_x = 1.55;
  g.theta = DegToRad(45.0);
  const Params p = FullResolution();
  TeeEstimator tde(p);
  const TeeEstimate& e = tde.Process(Render(g, p));
  Report("equal theta 45 far", g, e);
  EXPECT_TRUE(e.detected);
  EXPECT_FALSE(e.theta || e.radius || e.distance || e.length);

  // Once the far wall (x = 1.98 m) is inside the band everything is known again.
  g.start_x = 1.5;
  const TeeEstimate& in_view = tde.Process(Render(g, p));
  Report("equal theta 45 far wall just in", g, in_view);
  ExpectAllWithinTolerance(g, in_view);
}

TEST(TeeEstimator, AtDefaultPointSkipping) {
  TeeGeometry g;
  g.start_x = 1.3;
  g.theta = DegToRad(10.0);
  Params p;
  TeeEstimator tde(p);
  const TeeEstimate& e = tde.Process(Render(g, p));
  Report("equal theta 10 N_p=8", g, e);
  ExpectAllWithinTolerance(g, e);
}

TEST(TeeEstimator, NotDetectedWhileTheBranchIsHidden) {
  // O_T 1.7 m ahead: the far wall is beyond the band and the branch's side walls are hidden
  // behind the opening's near edge: no outer outliers in the band.
  TeeGeometry g;
  g.start_x = 1.7;
  const Params p = FullResolution();
  TeeEstimator tde(p);
  const TeeEstimate& e = tde.Process(Render(g, p));
  EXPECT_FALSE(e.detected);
}

TEST(TeeEstimator, StraightPipeAndUntrustedPoseReportNothing) {
  TeeGeometry g;
  g.start_x = 30.0;  // far beyond the view: a straight pipe
  const Params p = FullResolution();
  TeeEstimator tde(p);
  TeeWorkItem straight = Render(g, p);
  EXPECT_EQ(straight.points.size(), 0u);
  const TeeEstimate& e = tde.Process(straight);
  EXPECT_FALSE(e.detected);
  EXPECT_FALSE(e.theta || e.radius || e.distance || e.length);

  TeeGeometry near;
  TeeWorkItem item = Render(near, p);
  item.header.pose_ok = false;
  const TeeEstimate& untrusted = tde.Process(item);
  EXPECT_FALSE(untrusted.detected);
  EXPECT_FALSE(untrusted.theta || untrusted.radius);
}

TEST(TeeEstimator, ASingleOccupiedBandIsDetectedButNotEstimated) {
  // Outer outliers in one narrow C-band only: enough annuli for a detection, but the opening is
  // not seen as a whole (the circumcircle needs occupied bands on both sides of the brightest):
  // θ_T, r_B, Δx_T and l_T are all unknown.
  Params p;
  p.point_skip = 1;
  p.detection.min_points_per_annulus = 1;
  TeeWorkItem item;
  item.points.Reserve(64);
  item.header.pose_ok = true;
  item.header.pipe = test::CircularSection(0.25);
  const double theta = DegToRad(33.0);  // of the points; not expected back
  for (int k = 0; k < 20; ++k) {
    const double rho = 0.275 + 0.004 * k;  // through outer annuli 1..3
    item.points.Push({1.5f, static_cast<float>(rho * std::cos(theta)),
                      static_cast<float>(rho * std::sin(theta)), static_cast<float>(k)});
  }
  TeeEstimator tde(p);
  const TeeEstimate& e = tde.Process(item);
  ASSERT_TRUE(e.detected);
  EXPECT_FALSE(e.theta);
  EXPECT_FALSE(e.radius);
  EXPECT_FALSE(e.distance);
  EXPECT_FALSE(e.length);
}

// r_B under range noise on ray-cast tees: the paper's circumcircle against the along-ray fit of
// the branch cylinder (etde/branch_fit.h) on the same frames, θ_T every 30° and O_T at 1.0, 1.2
// and 1.4 m, N_p = 8, 4 mm of Gaussian range noise. The truth is the scene's r_B.
struct RadiusErrors {
  double sum_signed = 0.0;        // %
  double sum_abs = 0.0;           // %
  double sum_abs_distance = 0.0;  // mm
  int known = 0;
  double mean_signed() const { return known > 0 ? sum_signed / known : NAN; }
  double mean_abs() const { return known > 0 ? sum_abs / known : NAN; }
  double mean_abs_distance() const { return known > 0 ? sum_abs_distance / known : NAN; }
  void Add(const TeeEstimate& e, double truth, double truth_distance) {
    if (!e.radius || !e.distance) return;
    sum_abs_distance += 1e3 * std::abs(*e.distance - truth_distance);
    const double rel = 100.0 * (*e.radius - truth) / truth;
    sum_signed += rel;
    sum_abs += std::abs(rel);
    ++known;
  }
};

void ExpectAlongRayFitUnbiasedUnderNoise(double branch_radius) {
  Params paper_params;
  paper_params.tee.radius_feature = TeeRadiusFeature::kCircumcircle;
  Params fit_params;
  fit_params.tee.radius_feature = TeeRadiusFeature::kAlongRayFit;
  TeeEstimator paper_tde(paper_params), fit_tde(fit_params);
  RadiusErrors paper, fit;
  int frames = 0;
  std::uint64_t seed = 1;
  for (double theta_deg = -165.0; theta_deg < 180.0; theta_deg += 30.0) {
    for (const double start : {1.0, 1.2, 1.4}) {
      TeeGeometry g;
      g.branch_radius = branch_radius;
      g.theta = DegToRad(theta_deg);
      g.start_x = start;
      const TeeWorkItem item = Render(g, fit_params, 0.004, seed++);
      paper.Add(paper_tde.Process(item), branch_radius, start);
      fit.Add(fit_tde.Process(item), branch_radius, start);
      ++frames;
    }
  }
  std::printf(
      "[tee r_B %.3f m, 4 mm noise, %d frames] circumcircle: r_B mean %+.3f %% |e| %.3f %%, dx_T "
      "|e| %.2f mm (%d known) | along-ray fit: r_B mean %+.3f %% |e| %.3f %%, dx_T |e| %.2f mm (%d "
      "known)\n",
      branch_radius, frames, paper.mean_signed(), paper.mean_abs(), paper.mean_abs_distance(),
      paper.known, fit.mean_signed(), fit.mean_abs(), fit.mean_abs_distance(), fit.known);
  EXPECT_EQ(fit.known, frames);
  EXPECT_EQ(paper.known, frames);
  // Scatter: well below the circumcircle's.
  EXPECT_LT(fit.mean_abs(), 0.5 * paper.mean_abs());
  // Bias: the mean error within 3 standard errors of 0 (σ ≈ 1.25 × mean |e| for a normal).
  EXPECT_LT(std::abs(fit.mean_signed()), 3.0 * 1.25 * fit.mean_abs() / std::sqrt(fit.known));
}

TEST(TeeEstimator, AlongRayFitUnbiasedUnderRangeNoiseEqualTee) {
  ExpectAlongRayFitUnbiasedUnderNoise(0.2421);
}
TEST(TeeEstimator, AlongRayFitUnbiasedUnderRangeNoiseReducingTee) {
  ExpectAlongRayFitUnbiasedUnderNoise(0.15);
}

// The along-ray residual of a point on the branch cylinder is 0 at its exit range, equals the
// range error along the ray, and its derivatives match central differences.
TEST(BranchFit, AlongRayResidualAndItsDerivatives) {
  const Circle2d cylinder{{1.6, 0.01}, 0.2};
  // A point on the circle's far half, seen from the lens at the origin at a 3-D range of 1.9 m.
  const double psi = DegToRad(20.0);
  const Eigen::Vector2d on =
      cylinder.centre + cylinder.radius * Eigen::Vector2d(std::cos(psi), std::sin(psi));
  // (x, w)/t is the projection of the unit ray; its third component runs along b.
  const double t = 1.9;
  BranchResidual at;
  ASSERT_TRUE(BranchRayResidual(on.x(), on.y(), t, cylinder, 1.5, at));
  EXPECT_NEAR(at.residual, 0.0, 1e-12);
  // 3 mm farther along the same ray: residual +3 mm.
  BranchResidual far;
  const double k = (t + 0.003) / t;
  ASSERT_TRUE(BranchRayResidual(k * on.x(), k * on.y(), t + 0.003, cylinder, 1.5, far));
  EXPECT_NEAR(far.residual, 0.003, 1e-12);
  // Derivatives by x_c, w_c, r against central differences.
  const double h = 1e-6;
  for (int j = 0; j < 3; ++j) {
    Circle2d plus = cylinder, minus = cylinder;
    if (j < 2) {
      plus.centre[j] += h;
      minus.centre[j] -= h;
    } else {
      plus.radius += h;
      minus.radius -= h;
    }
    BranchResidual rp, rm;
    ASSERT_TRUE(BranchRayResidual(on.x(), on.y(), t, plus, 1.5, rp));
    ASSERT_TRUE(BranchRayResidual(on.x(), on.y(), t, minus, 1.5, rm));
    EXPECT_NEAR(at.jacobian[j], (rp.residual - rm.residual) / (2.0 * h), 1e-6) << "parameter " << j;
  }
  // A ray that misses the cylinder has no residual.
  BranchResidual miss;
  EXPECT_FALSE(BranchRayResidual(1.0, 0.5, 1.2, cylinder, 1.5, miss));
}

TEST(Circumcircle, KnownTriangles) {
  // 3-4-5 right triangle: the circumradius is half the hypotenuse, the centre its midpoint.
  const Eigen::Vector2d a(0.0, 0.0), b(3.0, 0.0), c(0.0, 4.0);
  const std::optional<Circle2d> circle = Circumcircle(a, b, c);
  ASSERT_TRUE(circle);
  EXPECT_NEAR(circle->radius, 2.5, 1e-12);
  EXPECT_NEAR(circle->centre.x(), 1.5, 1e-12);
  EXPECT_NEAR(circle->centre.y(), 2.0, 1e-12);
  // Equilateral triangle of side s: R = s / sqrt(3).
  const double s = 0.7;
  const std::optional<double> r =
      CircumRadius({0.0, 0.0}, {s, 0.0}, {0.5 * s, 0.5 * std::sqrt(3.0) * s});
  ASSERT_TRUE(r);
  EXPECT_NEAR(*r, s / std::sqrt(3.0), 1e-12);
  // Three points of a known circle.
  const Eigen::Vector2d o(1.9, -0.3);
  const double radius = 0.246;
  auto on = [&](double deg) {
    return Eigen::Vector2d(
        o + radius * Eigen::Vector2d(std::cos(DegToRad(deg)), std::sin(DegToRad(deg))));
  };
  const std::optional<Circle2d> fit = Circumcircle(on(0.0), on(100.0), on(-80.0));
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->radius, radius, 1e-12);
  EXPECT_NEAR((fit->centre - o).norm(), 0.0, 1e-12);
}

TEST(Circumcircle, DegenerateTrianglesAreUnknown) {
  EXPECT_FALSE(CircumRadius({0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0}));     // collinear
  EXPECT_FALSE(CircumRadius({0.0, 0.0}, {0.0, 0.0}, {1.0, 1.0}));     // repeated point
  EXPECT_FALSE(CircumRadius({0.0, 0.0}, {1.0, 0.0}, {2.0, 0.0005}));  // nearly collinear
  EXPECT_TRUE(CircumRadius({0.0, 0.0}, {1.0, 0.0}, {2.0, 0.01}));     // thin but measurable
}

}  // namespace
}  // namespace etde
