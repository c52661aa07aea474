// The range bias that one-bounce multipath (etde/tof_multipath.h) gives the wall of a long,
// straight circular pipe of radius R and Lambertian albedo ρ, seen by a continuous-wave ToF
// camera on the pipe's axis looking along it (issue 16). The pose fit subtracts it from each
// sample's range before the along-ray fit (RU-EPD), whose residual is otherwise biased by the
// indirect light (+17…54 mm at 0.44–1.96 m for R = 242 mm, ρ = 0.5: docs/results.md).
//
// The camera lights what it sees, so the lit wall is the part of the cylinder inside the
// frustum. A pixel's phasor at frequency f_k is ρ_X e^{2iκt} (D + Σ_P ρ Ω_P T(P, X) e^{iκΔ_P})
// with the direct term D = cos ι / t², the kernel T and solid angle Ω_P of tof_multipath.h, and
// the path excess Δ_P = t_P + |X − P| − t ≥ 0 (κ = 2π f_k / c). Scaled by R the geometry is the
// same in the image (Ω, cos and T·t² do not change), only Δ grows with R. So the table is built
// once on the unit cylinder as, per receiver direction, the indirect weight binned by Δ / R; a
// radius turns it into the range bias b = Σ_k f_k² arg(1 + Z_k / D) / (2κ_k) / Σ_k f_k² (the
// f²-weighted mean of the two unwrapped frequencies' ranges, as UnwrapRange) in ~1 ms.
// Receiver directions: the ray's tangent of its angle to the axis, tan α = R / x (log-spaced),
// and its azimuth folded into [0, π/2] (the centred frustum is symmetric about Y and Z).
// First order in the camera's pose: the ray's direction is taken in the pipe frame (the fitted
// tilt), the lens offset from the axis is neglected, and the wall beyond 40 R is dark.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <vector>

#include "etde/params.h"

namespace etde {

class StraightPipeMultipathBias {
 public:
  // Builds the radius-free table for the camera's pinhole model (f_x = (w/2) / tan(hfov/2),
  // likewise f_y) and the two modulation frequencies. Allocates; ~0.1 s, once.
  StraightPipeMultipathBias(const CameraParams& camera, double albedo, double frequency_1_hz,
                            double frequency_2_hz);

  // The per-direction range bias for pipe radius `radius_m`. Never allocates.
  void SetRadius(double radius_m);
  double radius() const { return radius_; }  // 0 until SetRadius
  // SetRadius when `radius_m` differs from radius() by more than kRadiusTolerance of it (the
  // bias grows about linearly with R: 1 % of R is ≤ 0.6 mm of range at 1.2 m).
  void FollowRadius(double radius_m) {
    if (!(std::abs(radius_m - radius_) <= kRadiusTolerance * radius_m)) SetRadius(radius_m);
  }
  // The table's radius is `radius_m`'s within kRadiusTolerance.
  bool Follows(double radius_m) const {
    return std::abs(radius_m - radius_) <= kRadiusTolerance * radius_m;
  }
  static constexpr double kRadiusTolerance = 0.01;

  // The predicted range bias (m, > 0: measured too long) of the wall point along `ray` (any
  // length; pipe frame, X along the axis). 0 before SetRadius.
  double Bias(const Eigen::Vector3d& ray) const;
  // The bias of the wall point `x_m` ahead of the lens along the axis, the mean over azimuths
  // 0, 45° and 90° (they differ by < 1 mm beyond X = 0.75 m): the cheap per-point form for the
  // ETDE band's points (TransformToScs). 0 before SetRadius.
  double AxialBias(double x_m) const;

 private:
  static constexpr int kRhoNodes = 64;  // tan α from kRhoMin to the frustum's corner
  static constexpr int kPhiNodes = 9;   // azimuth 0 … π/2
  static constexpr int kBins = 128;     // Δ / R in bins of kBinWidth, the last one open
  static constexpr double kBinWidth = 0.25;
  static constexpr int kNodes = kRhoNodes * kPhiNodes;
  static constexpr int kAxialNodes = 801;  // X / R = 0, 0.05, …, 40
  static constexpr double kAxialStep = 0.05;

  std::array<double, 2> kappa_{};   // 2π f_k / c
  std::array<double, 2> weight_{};  // f_k² / Σ f²
  double log_rho_min_ = 0.0;
  double log_rho_step_ = 1.0;
  double radius_ = 0.0;
  std::vector<double> direct_;               // D at each node, unit radius
  std::vector<double> bin_w_;                // kNodes × kBins: Σ ρ Ω T per bin, unit radius
  std::vector<double> bin_mean_;             // kNodes × kBins: the bin's weighted mean Δ / R
  std::array<double, kNodes> bias_{};        // at radius_
  std::array<double, kAxialNodes> axial_{};  // AxialBias at radius_
};

}  // namespace etde
