#include "etde/elbow_direction.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace etde {

ElbowDirectionEstimator::ElbowDirectionEstimator(const Params& p)
    : x_near_(p.bands.etde_near_m),
      band_width_(p.elbow.xband_width_m),
      margin_(p.detection.wall_margin_m),
      min_points_(p.elbow.min_points_per_band),
      feature_(p.elbow.direction_feature),
      bands_(static_cast<std::size_t>(
          std::max(1.0, std::ceil((p.bands.etde_far_m - p.bands.etde_near_m) / band_width_)))) {}

bool ElbowDirectionEstimator::CircleCentre(const Band& b, double& cy, double& cz) {
  // Kåsa: minimise Σ(q + D y + E z + F)², q = y² + z², over (D, E, F), coordinates relative
  // to the band's first point; the centre is (−D/2, −E/2). Normal equations in the sums kept
  // per band (sy, sz from the running sums shifted to the same origin).
  const double n = b.count;
  const double sy = b.sum_y - n * b.y0, sz = b.sum_z - n * b.z0;
  Eigen::Matrix3d a;
  a << b.syy, b.syz, sy, b.syz, b.szz, sz, sy, sz, n;
  const Eigen::Vector3d rhs(-b.sqy, -b.sqz, -b.sq);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(a);
  if (!(eig.eigenvalues()(0) > 1e-12 * eig.eigenvalues()(2))) return false;
  const Eigen::Vector3d sol = a.ldlt().solve(rhs);
  cy = b.y0 - 0.5 * sol(0);
  cz = b.z0 - 0.5 * sol(1);
  return std::isfinite(cy) && std::isfinite(cz);
}

std::optional<double> ElbowDirectionEstimator::Estimate(const ScsCloud& points,
                                                        const EllipticWall& wall) {
  std::fill(bands_.begin(), bands_.end(), Band{});
  const int n = static_cast<int>(bands_.size());
  for (const ScsPoint& p : points) {
    const int b = static_cast<int>(std::floor((p.x - x_near_) / band_width_));
    if (b < 0 || b >= n) continue;
    Band& band = bands_[b];
    if (band.count == 0) {
      band.y0 = p.y;
      band.z0 = p.z;
    }
    band.sum_y += p.y;
    band.sum_z += p.z;
    ++band.count;
    band.inner += wall.RadialOffset(p.y, p.z) < -margin_;
    const double y = p.y - band.y0, z = p.z - band.z0, q = y * y + z * z;
    band.syy += y * y;
    band.syz += y * z;
    band.szz += z * z;
    band.sq += q;
    band.sqy += q * y;
    band.sqz += q * z;
  }
  // Σ w_i (cos a_i, sin a_i) with w_i = |c_i| is Σ (y_i, z_i): the weighted circular mean.
  double sum_y = 0.0, sum_z = 0.0;
  bands_used_ = 0;
  for (const Band& band : bands_) {
    if (band.count < min_points_ || band.inner == 0) continue;
    double cy = band.sum_y / band.count, cz = band.sum_z / band.count;
    if (feature_ == DirectionFeature::kCircleCentre && !CircleCentre(band, cy, cz)) continue;
    sum_y += cy;
    sum_z += cz;
    ++bands_used_;
  }
  if (bands_used_ == 0 || !(std::hypot(sum_y, sum_z) > 0.0)) return std::nullopt;
  return std::atan2(sum_z, sum_y);  // Eq. θ_E (§4.3.1), wrap-safe form
}

}  // namespace etde
