// The straight pipe's elliptic wall in the SCS Y-Z plane, evaluated per point without
// trigonometry: ρ − r(θ), the radial distance of a point from the wall (§4.2).
#pragma once

#include <cmath>

#include "etde/work_items.h"

namespace etde {

class EllipticWall {
 public:
  // A section with a non-positive diameter is "no model": every offset is NaN.
  explicit EllipticWall(const PipeSection& section)
      : inv_a_(section.d_max > 0.0 ? 2.0 / section.d_max : NAN),
        inv_b_(section.d_min > 0.0 ? 2.0 / section.d_min : NAN),
        cos_psi_(std::cos(section.ovality_angle)),
        sin_psi_(std::sin(section.ovality_angle)) {}

  // Wall radius r(θ) in the direction of (y, z); identical to PipeSection::WallRadius(atan2(z,
  // y)) (the polar ellipse r = ab / sqrt(b²cos² + a²sin²) written with cos = y'/ρ, sin = z'/ρ).
  double Radius(double y, double z) const {
    const double rho = std::sqrt(y * y + z * z);
    const double q = Normalized(y, z);
    return q > 0.0 ? rho / q : 1.0 / inv_a_;
  }
  // ρ − r(θ): negative inside the wall (inner outliers), positive outside (outer outliers).
  double RadialOffset(double y, double z) const {
    const double rho = std::sqrt(y * y + z * z);
    const double q = Normalized(y, z);
    return q > 0.0 ? rho - rho / q : -1.0 / inv_a_;
  }

 private:
  // sqrt((y'/a)² + (z'/b)²) with (y', z') in the ellipse's axes: 1 on the wall.
  double Normalized(double y, double z) const {
    const double yp = (y * cos_psi_ + z * sin_psi_) * inv_a_;
    const double zp = (-y * sin_psi_ + z * cos_psi_) * inv_b_;
    return std::sqrt(yp * yp + zp * zp);
  }

  double inv_a_, inv_b_, cos_psi_, sin_psi_;
};

}  // namespace etde
