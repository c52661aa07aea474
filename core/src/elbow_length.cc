#include "etde/elbow_length.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "etde/elbow_plane.h"

namespace etde {

ElbowLengthEstimator::ElbowLengthEstimator(const Params& p) : elbow_(p.elbow), bands_(kMaxBands) {}

std::optional<double> ElbowLengthEstimator::Estimate(const ScsCloud& points, double theta,
                                                     const ElbowTangent& t) {
  const double big_r = t.radius;
  const double outer = t.radius + t.tube_radius;  // R_E + r_E: the extrados about O_E
  if (!(big_r > 0.0) || !(outer > big_r)) return std::nullopt;
  // Band width δ_xE along the extrados; at most kMaxBands over φ in (0, π].
  const double width = std::max(elbow_.xband_width_m / outer, std::numbers::pi / kMaxBands);
  const int n = std::min(kMaxBands, static_cast<int>(std::ceil(std::numbers::pi / width)));
  std::fill(bands_.begin(), bands_.begin() + n, Band{});
  const ElbowPlane plane(theta);
  for (const ScsPoint& p : points) {
    if (std::abs(plane.OffPlane(p.y, p.z)) >= elbow_.plane_distance_m) continue;  // δ_dE
    const double u = plane.InPlane(p.y, p.z);
    const double ax = p.x - t.start_x;  // from O_E = (x_SE, R_E), in-plane
    const double au = u - big_r;
    if (ax * ax + au * au <= big_r * big_r) continue;  // intrados half of the tube
    const double phi = std::atan2(ax, -au);            // 0 at S_E, growing along the bend
    if (!(phi > 0.0)) continue;
    const int b = std::min(n - 1, static_cast<int>(phi / width));
    bands_[b].sum_x += p.x;
    bands_[b].sum_u += u;
    ++bands_[b].count;
  }
  int prev = -1;
  double prev_dev = 0.0, prev_phi = 0.0;
  for (int b = 0; b < n; ++b) {
    const Band& band = bands_[b];
    if (band.count < elbow_.min_points_per_band) continue;
    const double ax = band.sum_x / band.count - t.start_x;
    const double au = band.sum_u / band.count - big_r;
    const double dev = std::hypot(ax, au) - outer;  // |O_E M_i| − (R_E + r_E)
    const double phi = std::atan2(ax, -au);
    if (dev < elbow_.deviation_threshold_m) {
      prev = b;
      prev_dev = dev;
      prev_phi = phi;
      continue;
    }
    // First deviating centroid: it needs a torus centroid right before it (at most one empty
    // band between), else the crossing is not observed.
    if (prev < 0 || b - prev > 2) return std::nullopt;
    const double f = (elbow_.deviation_threshold_m - prev_dev) / (dev - prev_dev);
    const double phi_i = prev_phi + f * (phi - prev_phi);
    const double compensation = std::acos(outer / (outer + elbow_.deviation_threshold_m));
    return big_r * phi_i - big_r * compensation;  // Eq. l_E (§4.3.4)
  }
  return std::nullopt;
}

}  // namespace etde
