#include "etde/multipath_bias.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

#include "etde/tof_multipath.h"

namespace etde {

namespace {

// The lit wall on the unit cylinder: kPatchAzimuths around, axial cells growing by kPatchGrowth
// from the frustum's corner out to kLitLength radii (a patch at x subtends ∝ x⁻³, its transfer
// to a near receiver ∝ x⁻², so the wall beyond 40 R adds < 1e-4 of the indirect light).
constexpr int kPatchAzimuths = 128;
constexpr double kPatchGrowth = 1.04;
constexpr double kLitLength = 40.0;

}  // namespace

StraightPipeMultipathBias::StraightPipeMultipathBias(const CameraParams& camera, double albedo,
                                                     double frequency_1_hz, double frequency_2_hz)
    : direct_(kNodes), bin_w_(kNodes * kBins), bin_mean_(kNodes * kBins) {
  const std::array<double, 2> f{frequency_1_hz, frequency_2_hz};
  for (int k = 0; k < 2; ++k) {
    kappa_[k] = 2.0 * std::numbers::pi * f[k] / kSpeedOfLight;
    weight_[k] = f[k] * f[k] / (f[0] * f[0] + f[1] * f[1]);
  }
  // The frustum in the image plane (tan of the half fields of view), as the simulator's pinhole.
  const double tan_y = std::tan(0.5 * camera.hfov);
  const double tan_z = std::tan(0.5 * camera.vfov);
  const double rho_corner = std::hypot(tan_y, tan_z);
  log_rho_min_ = std::log(1.0 / kLitLength);
  log_rho_step_ = (std::log(rho_corner) - log_rho_min_) / (kRhoNodes - 1);

  std::vector<WallPatch> patches;
  const double d_phi = 2.0 * std::numbers::pi / kPatchAzimuths;
  for (double x0 = 1.0 / rho_corner; x0 < kLitLength; x0 *= kPatchGrowth) {
    const double x1 = x0 * kPatchGrowth;
    const double x = 0.5 * (x0 + x1);
    for (int n = 0; n < kPatchAzimuths; ++n) {
      const double phi = (n + 0.5) * d_phi;
      const double c = std::cos(phi), s = std::sin(phi);
      if (std::abs(c) > tan_y * x || std::abs(s) > tan_z * x) continue;  // outside the frustum
      const Eigen::Vector3d p(x, c, s);
      const double t = p.norm();
      // Ω = area · cos θ / t², cos θ = (distance to the axis) / t = 1 / t.
      patches.push_back({p, Eigen::Vector3d(0.0, -c, -s), albedo, (x1 - x0) * d_phi / (t * t * t)});
    }
  }

  for (int jr = 0; jr < kRhoNodes; ++jr) {
    const double rho = std::exp(log_rho_min_ + jr * log_rho_step_);
    for (int jp = 0; jp < kPhiNodes; ++jp) {
      const double phi = 0.5 * std::numbers::pi * jp / (kPhiNodes - 1);
      const Eigen::Vector3d x(1.0 / rho, std::cos(phi), std::sin(phi));
      const Eigen::Vector3d n_x(0.0, -x.y(), -x.z());
      const double t = x.norm();
      const int node = jr * kPhiNodes + jp;
      direct_[node] = 1.0 / (t * t * t);  // cos ι / t², cos ι = 1 / t
      double* w = &bin_w_[node * kBins];
      double* m = &bin_mean_[node * kBins];
      for (const WallPatch& p : patches) {
        const double a = p.albedo * p.solid_angle * LambertTransfer(p.position, p.normal, x, n_x);
        if (a == 0.0) continue;
        const double excess = p.position.norm() + (x - p.position).norm() - t;
        const int b = std::min(static_cast<int>(excess / kBinWidth), kBins - 1);
        w[b] += a;
        m[b] += a * excess;
      }
      for (int b = 0; b < kBins; ++b) m[b] = w[b] > 0.0 ? m[b] / w[b] : 0.0;
    }
  }
}

void StraightPipeMultipathBias::SetRadius(double radius_m) {
  radius_ = radius_m;
  for (int node = 0; node < kNodes; ++node) {
    const double* w = &bin_w_[node * kBins];
    const double* m = &bin_mean_[node * kBins];
    double bias = 0.0;
    for (int k = 0; k < 2; ++k) {
      std::complex<double> z = direct_[node];
      for (int b = 0; b < kBins; ++b) {
        if (w[b] > 0.0) z += std::polar(w[b], kappa_[k] * radius_m * m[b]);
      }
      bias += weight_[k] * std::arg(z) / (2.0 * kappa_[k]);
    }
    bias_[node] = bias;
  }
  for (int j = 0; j < kAxialNodes; ++j) {
    const double x = std::max(j, 1) * kAxialStep;
    axial_[j] =
        (Bias({x, 1.0, 0.0}) + Bias({x, std::sqrt(0.5), std::sqrt(0.5)}) + Bias({x, 0.0, 1.0})) /
        3.0;
  }
}

double StraightPipeMultipathBias::AxialBias(double x_m) const {
  if (!(radius_ > 0.0) || !(x_m > 0.0)) return 0.0;
  const double u = std::min(x_m / (radius_ * kAxialStep), kAxialNodes - 1.0);
  const int j = std::min(static_cast<int>(u), kAxialNodes - 2);
  const double f = u - j;
  return (1.0 - f) * axial_[j] + f * axial_[j + 1];
}

double StraightPipeMultipathBias::Bias(const Eigen::Vector3d& ray) const {
  if (!(radius_ > 0.0) || !(ray.x() > 0.0)) return 0.0;
  const double rho = std::hypot(ray.y(), ray.z()) / ray.x();
  if (!(rho > 0.0)) return 0.0;
  const double u = std::clamp((std::log(rho) - log_rho_min_) / log_rho_step_, 0.0,
                              static_cast<double>(kRhoNodes - 1));
  const double v =
      std::atan2(std::abs(ray.z()), std::abs(ray.y())) / (0.5 * std::numbers::pi) * (kPhiNodes - 1);
  const int ju = std::min(static_cast<int>(u), kRhoNodes - 2);
  const int jv = std::clamp(static_cast<int>(v), 0, kPhiNodes - 2);
  const double fu = u - ju, fv = std::clamp(v - jv, 0.0, 1.0);
  const auto at = [&](int r, int p) { return bias_[r * kPhiNodes + p]; };
  return (1.0 - fu) * ((1.0 - fv) * at(ju, jv) + fv * at(ju, jv + 1)) +
         fu * ((1.0 - fv) * at(ju + 1, jv) + fv * at(ju + 1, jv + 1));
}

}  // namespace etde
