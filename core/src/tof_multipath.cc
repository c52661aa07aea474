#include "etde/tof_multipath.h"

#include <cmath>
#include <limits>
#include <numbers>

namespace etde {

double LambertTransfer(const Eigen::Vector3d& p, const Eigen::Vector3d& n_p,
                       const Eigen::Vector3d& x, const Eigen::Vector3d& n_x) {
  const Eigen::Vector3d v = x - p;
  const double d2 = v.squaredNorm();
  if (!(d2 > 1e-12)) return 0.0;
  // cos θ_P · cos θ_X · d² = (n_P · v)(−n_X · v); one division by d⁴ and π.
  const double cp = n_p.dot(v);
  const double cx = -n_x.dot(v);
  if (cp <= 0.0 || cx <= 0.0) return 0.0;
  return cp * cx / (std::numbers::pi * d2 * d2);
}

void IndirectSum(std::span<const WallPatch> patches, const Eigen::Vector3d& x,
                 const Eigen::Vector3d& n_x, std::span<const double> kappa,
                 std::span<std::complex<double>> out) {
  for (auto& o : out) o = {0.0, 0.0};
  for (const WallPatch& p : patches) {
    const double w = p.albedo * p.solid_angle * LambertTransfer(p.position, p.normal, x, n_x);
    if (w == 0.0) continue;
    const double path = p.position.norm() + (x - p.position).norm();  // t_P + d
    for (std::size_t k = 0; k < kappa.size(); ++k) out[k] += std::polar(w, kappa[k] * path);
  }
}

double UnwrapRange(std::span<const double> frequency_hz, std::span<const double> phase,
                   double max_range_m) {
  const std::size_t n = frequency_hz.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  // Frequency k repeats every c / (2 f_k) of range; its wrapped range is phase / (4π f_k / c).
  const auto ambiguity = [&](std::size_t k) { return kSpeedOfLight / (2.0 * frequency_hz[k]); };
  const auto wrapped = [&](std::size_t k) {
    return phase[k] / (2.0 * std::numbers::pi) * ambiguity(k);
  };
  const double a0 = ambiguity(0);
  const int wraps = static_cast<int>(std::ceil(max_range_m / a0));
  double best_cost = std::numeric_limits<double>::infinity();
  double best_range = wrapped(0);
  for (int w0 = 0; w0 < wraps; ++w0) {
    const double r0 = wrapped(0) + w0 * a0;
    double cost = 0.0;
    double sum = frequency_hz[0] * frequency_hz[0] * r0;
    double weight = frequency_hz[0] * frequency_hz[0];
    for (std::size_t k = 1; k < n; ++k) {
      const double ak = ambiguity(k);
      const double rk = wrapped(k) + std::round((r0 - wrapped(k)) / ak) * ak;
      cost += (rk - r0) * (rk - r0);
      const double f2 = frequency_hz[k] * frequency_hz[k];
      sum += f2 * rk;
      weight += f2;
    }
    if (cost < best_cost) {
      best_cost = cost;
      best_range = sum / weight;
    }
  }
  return best_range;
}

}  // namespace etde
