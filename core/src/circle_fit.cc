#include "etde/circle_fit.h"

#include <cmath>

namespace etde {

Eigen::Vector2d KasaCircleSums::Mean() const {
  if (count_ == 0) return origin_;
  return origin_ + Eigen::Vector2d(sx_, sy_) / static_cast<double>(count_);
}

std::optional<Circle2d> KasaCircleSums::Solve() const {
  if (count_ < 3) return std::nullopt;
  const double n = static_cast<double>(count_);
  const double mx = sx_ / n, my = sy_ / n;
  // Second moments about the mean: the points' scatter matrix C.
  const double cxx = sxx_ - n * mx * mx, cxy = sxy_ - n * mx * my, cyy = syy_ - n * my * my;
  // Its eigenvalues in closed form: collinear points have no spread across their line.
  const double half_trace = 0.5 * (cxx + cyy);
  const double half_gap = std::hypot(0.5 * (cxx - cyy), cxy);
  const double spread_across = half_trace - half_gap, spread_along = half_trace + half_gap;
  if (!(spread_along > 0.0) || !(spread_across > kMinSpreadRatio * spread_along))
    return std::nullopt;
  // With u = p − mean and q_u = |u|²: Σu = 0, so the normal equations of
  // min Σ(q_u + D u_x + E u_y + F)² separate into C·(D, E) = −(Σq_u u_x, Σq_u u_y) and
  // F = −Σq_u / n. The moments of q_u follow from those about the origin.
  const double tqx = sqx_ - mx * sq_ - 2.0 * (mx * cxx + my * cxy);
  const double tqy = sqy_ - my * sq_ - 2.0 * (mx * cxy + my * cyy);
  const double mean_q = sq_ / n - (mx * mx + my * my);  // Σq_u / n
  const double det = cxx * cyy - cxy * cxy;
  const double d = -(cyy * tqx - cxy * tqy) / det;
  const double e = -(cxx * tqy - cxy * tqx) / det;
  const Eigen::Vector2d centre_u(-0.5 * d, -0.5 * e);
  const double r2 = centre_u.squaredNorm() + mean_q;  // |c|² − F
  if (!(r2 > 0.0) || !centre_u.allFinite()) return std::nullopt;
  return Circle2d{origin_ + Eigen::Vector2d(mx, my) + centre_u, std::sqrt(r2)};
}

std::optional<Circle2d> FitCircleKasa(std::span<const Eigen::Vector2d> points) {
  if (points.empty()) return std::nullopt;
  KasaCircleSums sums(points.front());
  for (const Eigen::Vector2d& p : points) sums.Add(p);
  return sums.Solve();
}

}  // namespace etde
