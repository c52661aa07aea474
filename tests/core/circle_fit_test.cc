// The one Kåsa circle fit (circle_fit.h) against closed-form expectations: exact on points of a
// known circle, the least-squares circle of a symmetric noisy ring, independent of the origin
// its sums are taken about, and unknown for degenerate point sets.
#include "etde/circle_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace etde {
namespace {

std::vector<Eigen::Vector2d> Arc(const Eigen::Vector2d& centre, double radius, double from_deg,
                                 double to_deg, int n) {
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < n; ++i) {
    const double a = (from_deg + (to_deg - from_deg) * i / (n - 1)) * std::numbers::pi / 180.0;
    points.push_back(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  return points;
}

TEST(KasaCircleFit, ExactOnPointsOfACircle) {
  const Eigen::Vector2d centre(1.9, -0.3);
  // A whole ring, and a 60° arc (the visible wall of a band, the extrados centroid curve).
  for (const auto& [from, to] : {std::pair{0.0, 350.0}, std::pair{-20.0, 40.0}}) {
    const std::optional<Circle2d> fit = FitCircleKasa(Arc(centre, 0.246, from, to, 25));
    ASSERT_TRUE(fit) << from << ".." << to;
    EXPECT_NEAR(fit->radius, 0.246, 1e-12);
    EXPECT_NEAR((fit->centre - centre).norm(), 0.0, 1e-12);
  }
  // Three points: the circumcircle (circumcircle.h).
  const std::vector<Eigen::Vector2d> three = Arc(centre, 0.5, 10.0, 130.0, 3);
  const std::optional<Circle2d> fit = FitCircleKasa(three);
  const std::optional<Circle2d> circum = Circumcircle(three[0], three[1], three[2]);
  ASSERT_TRUE(fit && circum);
  EXPECT_NEAR(fit->radius, circum->radius, 1e-12);
  EXPECT_NEAR((fit->centre - circum->centre).norm(), 0.0, 1e-12);
}

TEST(KasaCircleFit, SymmetricRadialNoise) {
  // Points at radii r ± d alternating around the full circle: by symmetry the centre is exact,
  // and the Kåsa radius is the root mean square of the radii, sqrt(r² + d²).
  const Eigen::Vector2d centre(-0.4, 0.7);
  const double r = 0.3, d = 0.004;
  KasaCircleSums sums(Eigen::Vector2d(0.1, 0.1));
  for (int i = 0; i < 72; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 72.0;
    const double radius = (i / 2) % 2 == 0 ? r + d : r - d;  // pairs, so each half-turn balances
    sums.Add(centre + radius * Eigen::Vector2d(std::cos(a), std::sin(a)));
  }
  const std::optional<Circle2d> fit = sums.Solve();
  ASSERT_TRUE(fit);
  EXPECT_NEAR((fit->centre - centre).norm(), 0.0, 1e-12);
  EXPECT_NEAR(fit->radius, std::sqrt(r * r + d * d), 1e-12);
}

TEST(KasaCircleFit, TheOriginOfTheSumsDoesNotChangeTheCircle) {
  const std::vector<Eigen::Vector2d> points = Arc({0.2, 0.05}, 0.24, 30.0, 250.0, 40);
  const std::optional<Circle2d> reference = FitCircleKasa(points);
  ASSERT_TRUE(reference);
  for (const Eigen::Vector2d& origin :
       {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.2, 0.05), Eigen::Vector2d(3.0, -2.0)}) {
    KasaCircleSums sums(origin);
    for (const Eigen::Vector2d& p : points) sums.Add(p);
    const std::optional<Circle2d> fit = sums.Solve();
    ASSERT_TRUE(fit);
    EXPECT_NEAR(fit->radius, reference->radius, 1e-12);
    EXPECT_NEAR((fit->centre - reference->centre).norm(), 0.0, 1e-12);
    EXPECT_EQ(sums.count(), 40);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& p : points) mean += p / 40.0;
    EXPECT_NEAR((sums.Mean() - mean).norm(), 0.0, 1e-14);
  }
}

TEST(KasaCircleFit, DegenerateSetsAreUnknown) {
  EXPECT_FALSE(FitCircleKasa({}));
  const std::vector<Eigen::Vector2d> two = {{0.0, 0.0}, {1.0, 1.0}};
  EXPECT_FALSE(FitCircleKasa(two));
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 10; ++i) line.push_back({0.1 * i, 0.05 * i});
  EXPECT_FALSE(FitCircleKasa(line));  // collinear
  const std::vector<Eigen::Vector2d> same(5, Eigen::Vector2d(0.3, 0.3));
  EXPECT_FALSE(FitCircleKasa(same));  // one point five times
  // Across the line 1e-6 of the extent (variance ratio 1e-12 < 1e-10): nearly collinear.
  std::vector<Eigen::Vector2d> flat;
  for (int i = 0; i < 10; ++i) flat.push_back({0.1 * i, i % 2 == 0 ? 0.0 : 1e-7});
  EXPECT_FALSE(FitCircleKasa(flat));
  // A shallow but measurable arc (sagitta 1 mm over a 0.4 m chord) is a circle.
  EXPECT_TRUE(FitCircleKasa(Arc({0.0, -20.0}, 20.0, 89.4, 90.6, 9)));
}

}  // namespace
}  // namespace etde
