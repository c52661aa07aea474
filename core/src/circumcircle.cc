#include "etde/circumcircle.h"

#include <algorithm>
#include <cmath>

namespace etde {

namespace {

// Heron's area in its floating-point-stable ordering (sides sorted a ≥ b ≥ c); the product
// equals 16 s(s−a)(s−b)(s−c) of the paper's equation.
double HeronArea(double a, double b, double c) {
  if (a < b) std::swap(a, b);
  if (a < c) std::swap(a, c);
  if (b < c) std::swap(b, c);
  const double p = (a + (b + c)) * (c - (a - b)) * (c + (a - b)) * (a + (b - c));
  return p > 0.0 ? 0.25 * std::sqrt(p) : 0.0;
}

}  // namespace

std::optional<double> CircumRadius(const Eigen::Vector2d& pa, const Eigen::Vector2d& pb,
                                   const Eigen::Vector2d& pc, double min_area_ratio) {
  const double da = (pb - pc).norm();
  const double db = (pa - pc).norm();
  const double dc = (pa - pb).norm();
  const double area = HeronArea(da, db, dc);  // sqrt(s(s−d_a)(s−d_b)(s−d_c))
  const double longest = std::max({da, db, dc});
  if (!(longest > 0.0) || !(area > min_area_ratio * longest * longest)) return std::nullopt;
  return da * db * dc / (4.0 * area);  // Eq. (circumradius), §4.4.2
}

std::optional<Circle2d> Circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                     const Eigen::Vector2d& c, double min_area_ratio) {
  const std::optional<double> radius = CircumRadius(a, b, c, min_area_ratio);
  if (!radius) return std::nullopt;
  // Centre: the intersection of the perpendicular bisectors, relative to `a`.
  const Eigen::Vector2d u = b - a;
  const Eigen::Vector2d v = c - a;
  const double d = 2.0 * (u.x() * v.y() - u.y() * v.x());
  const double uu = u.squaredNorm();
  const double vv = v.squaredNorm();
  const Eigen::Vector2d offset((v.y() * uu - u.y() * vv) / d, (u.x() * vv - v.x() * uu) / d);
  return Circle2d{a + offset, *radius};
}

}  // namespace etde
