// §4.4.2: the circumcircle of three points, r_B = d_a d_b d_c / (4 sqrt(s(s−d_a)(s−d_b)(s−d_c))),
// s = (d_a + d_b + d_c) / 2 (the paper's circumradius equation, with Heron's area).
#pragma once

#include <Eigen/Core>
#include <optional>

namespace etde {

struct Circle2d {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

// Triangles whose area is below `min_area_ratio` × (longest side)² are nearly collinear: their
// circumradius is ill-conditioned (unbounded as the area → 0), so the result is unknown.
inline constexpr double kMinCircumcircleAreaRatio = 1e-3;

// The circumradius by the paper's equation; nullopt for a degenerate triangle.
std::optional<double> CircumRadius(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                   const Eigen::Vector2d& c,
                                   double min_area_ratio = kMinCircumcircleAreaRatio);

// Centre and radius of the circumcircle; nullopt for a degenerate triangle.
std::optional<Circle2d> Circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                     const Eigen::Vector2d& c,
                                     double min_area_ratio = kMinCircumcircleAreaRatio);

}  // namespace etde
