#include "etde/initial_cylinder.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "etde/circle_fit.h"
#include "etde/circumcircle.h"

namespace etde {

namespace {

constexpr int kInitRefits = 2;  // outlier-rejecting refits of each band's circle
// A seed circle's inlier band in the camera Y-Z plane: wide enough for the radial noise and the
// tilt's (< 1 mm) distortion of a band's cross-section, narrow against flying pixels.
constexpr double kSeedInlierM = 0.01;

// The Kåsa circle (circle_fit.h) of one band's points in the camera Y-Z plane that lie within
// `threshold` of the circle (centre, radius), and the mean X of those points. False with fewer
// than 3 of them or when they are (nearly) collinear.
bool KasaCircle(const SampleSet& s, int band, const Eigen::Vector2d& centre, double radius,
                double threshold, Eigen::Vector2d& centre_out, double& radius_out, double& mean_x) {
  KasaCircleSums sums(centre);
  double sum_x = 0.0;
  for (int i = 0; i < s.count; ++i) {
    const BandSample& b = s.samples[i];
    if (b.band != band) continue;
    const Eigen::Vector2d yz = b.point.tail<2>().cast<double>();
    if (std::abs((yz - centre).norm() - radius) > threshold) continue;
    sums.Add(yz);
    sum_x += b.point.x();
  }
  const std::optional<Circle2d> circle = sums.Solve();
  if (!circle) return false;
  centre_out = circle->centre;
  radius_out = circle->radius;
  mean_x = sum_x / sums.count();
  return true;
}

// A robust seed circle for one band: the circumcircle, among the triples of points a third of
// the band apart in cell order (i, i + n/3, i + 2n/3), that most points lie within kSeedInlierM
// of (ties: the smaller total deviation). Deterministic, n triples, no iteration; a minority of
// wrong points (up to a third or so) cannot outvote the wall.
bool SeedCircle(const SampleSet& s, int band, Eigen::Vector2d& centre, double& radius) {
  std::array<int, kMaxPosePoints> index{};
  int n = 0;
  for (int i = 0; i < s.count; ++i)
    if (s.samples[i].band == band) index[n++] = i;
  if (n < 3) return false;
  std::sort(index.begin(), index.begin() + n,
            [&](int a, int b) { return s.samples[a].cell < s.samples[b].cell; });
  auto yz = [&](int k) {
    return Eigen::Vector2d(s.samples[index[k % n]].point.tail<2>().cast<double>());
  };
  int best_inliers = 0;
  double best_deviation = 0.0;
  for (int i = 0; i < n; ++i) {
    const std::optional<Circle2d> circle = Circumcircle(yz(i), yz(i + n / 3), yz(i + (2 * n) / 3));
    if (!circle) continue;
    const Eigen::Vector2d& c = circle->centre;
    const double r = circle->radius;
    int inliers = 0;
    double deviation = 0.0;
    for (int k = 0; k < n; ++k) {
      const double d = std::abs((yz(k) - c).norm() - r);
      if (d < kSeedInlierM) {
        ++inliers;
        deviation += d;
      }
    }
    if (inliers > best_inliers || (inliers == best_inliers && deviation < best_deviation)) {
      best_inliers = inliers;
      best_deviation = deviation;
      centre = c;
      radius = r;
    }
  }
  return best_inliers >= 3;
}

}  // namespace

bool InitialCylinder(const SampleSet& samples, const Eigen::Vector3d& down_camera,
                     double outlier_threshold_m, EllipticCylinder& out) {
  Eigen::Vector3d centre[2];
  double radius[2];
  for (int band = 0; band < 2; ++band) {
    Eigen::Vector2d c;
    double r = 0.0, x = 0.0;
    if (!SeedCircle(samples, band, c, r)) return false;
    // Algebraic refits on the points near the seed (kSeedInlierM), then near the previous circle
    // by the points' own spread (4 robust σ, at most outlier_threshold_m).
    if (!KasaCircle(samples, band, c, r, kSeedInlierM, c, r, x)) return false;
    for (int round = 0; round < kInitRefits; ++round) {
      std::array<double, kMaxPosePoints> spread{};
      int n = 0;
      for (int i = 0; i < samples.count; ++i) {
        const BandSample& b = samples.samples[i];
        if (b.band == band)
          spread[n++] = std::abs((b.point.tail<2>().cast<double>() - c).norm() - r);
      }
      std::nth_element(spread.begin(), spread.begin() + n / 2, spread.begin() + n);
      const double threshold = std::clamp(4.0 * 1.4826 * spread[n / 2], 1e-4, outlier_threshold_m);
      Eigen::Vector2d c_new;
      double r_new = 0.0, x_new = 0.0;
      if (!KasaCircle(samples, band, c, r, threshold, c_new, r_new, x_new)) break;
      c = c_new;
      r = r_new;
      x = x_new;
    }
    centre[band] = {x, c.x(), c.y()};
    radius[band] = r;
  }
  const Eigen::Vector3d axis = centre[1] - centre[0];
  if (!(axis.x() > 0.0)) return false;
  out = CylinderFromAxis(centre[0], axis, 0.5 * (radius[0] + radius[1]), down_camera);
  return true;
}

}  // namespace etde
