// Algebraic (Kåsa) least-squares circle through 2-D points: minimises Σ(x² + y² + Dx + Ey + F)²,
// a linear solve (no iteration, no allocation). Exact for points on a circle. The one Kåsa fit of
// the code: the first-frame pose (each band's cross-section, initial_cylinder.h), the elbow
// direction (each X-band's centre, §4.3.1) and the extrados centroid curve near the tangent point
// (§4.3.2).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>

#include "etde/circumcircle.h"

namespace etde {

// The fit's running sums: points are added one at a time, so a caller fits many circles in one
// pass over its points (one per band) without storing them. The sums are taken about `origin`,
// which the caller puts near the points (their first point, a previous centre) so that they
// stay well conditioned; Solve moves them to the points' mean, where the normal equations
// separate into a 2×2 system for the centre.
class KasaCircleSums {
 public:
  KasaCircleSums() = default;  // sums about the origin
  explicit KasaCircleSums(const Eigen::Vector2d& origin) : origin_(origin) {}

  void Add(const Eigen::Vector2d& p) {
    const double x = p.x() - origin_.x(), y = p.y() - origin_.y(), q = x * x + y * y;
    ++count_;
    sx_ += x;
    sy_ += y;
    sxx_ += x * x;
    sxy_ += x * y;
    syy_ += y * y;
    sq_ += q;
    sqx_ += q * x;
    sqy_ += q * y;
  }
  int count() const { return count_; }
  // The points' mean (their centroid); the origin when there are none.
  Eigen::Vector2d Mean() const;
  // nullopt with fewer than 3 points, or when they are (nearly) collinear: their spread across
  // their principal line is at most kMinSpreadRatio of the spread along it (variances), where a
  // circle through them is unbounded and its centre meaningless.
  std::optional<Circle2d> Solve() const;

  static constexpr double kMinSpreadRatio = 1e-10;

 private:
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int count_ = 0;
  double sx_ = 0.0, sy_ = 0.0, sxx_ = 0.0, sxy_ = 0.0, syy_ = 0.0;
  double sq_ = 0.0, sqx_ = 0.0, sqy_ = 0.0;  // Σq, Σq·x, Σq·y with q = x² + y²
};

// The fit of a stored set of points (KasaCircleSums about the first point).
std::optional<Circle2d> FitCircleKasa(std::span<const Eigen::Vector2d> points);

}  // namespace etde
