// One-bounce multipath of a continuous-wave ToF camera (issue 16). The light source sits at the
// lens and lights what the camera sees; every lit wall patch P re-emits as a Lambertian source,
// so a wall point X receives, besides the direct light, light along lens → P → X and the pixel
// measures the phase of the phasor sum (Fuchs 2010; Jiménez et al. 2014, docs/glossary.md).
//
// The one kernel of the simulator (tools/sim) and of the pose fit's multipath correction
// (etde/multipath_bias.h), so both use the same physics.
//
// Units as the simulator's amplitude a = albedo · cos(incidence) / (range / 1 m)²: the direct
// phasor of a pixel is a_d · e^{iκ·2t}; the one-bounce phasor is
//   a_i = ρ_X Σ_P ρ_P Ω_P cos θ_P cos θ_X / (π d²) · e^{iκ(t_P + d + t)}
// with Ω_P the solid angle the patch fills in the camera (power on a patch = Ω_P: its area
// Ω_P t_P² / cos θ_P cancels the source's cos θ_P / t_P²), θ_P, θ_X the angles of P→X to the
// two normals, d = |P − X|, and κ = 2π f / c the phase per metre of path at modulation
// frequency f. Occlusion between wall points is not modelled (none inside a straight pipe or a
// tee's run; the intrados of an elbow can hide a few patches).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <span>
#include <vector>

namespace etde {

inline constexpr double kSpeedOfLight = 299792458.0;  // m/s

// A lit wall patch, in the camera frame (lens at the origin).
struct WallPatch {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  // unit, facing the lens
  double albedo = 0.0;                                // ρ_P
  double solid_angle = 0.0;                           // Ω_P, steradians
};

// The Lambertian point-to-point transfer cos θ_P cos θ_X / (π d²) (symmetric in P and X); 0
// when either faces away from the other.
double LambertTransfer(const Eigen::Vector3d& p, const Eigen::Vector3d& n_p,
                       const Eigen::Vector3d& x, const Eigen::Vector3d& n_x);

// Σ_P ρ_P Ω_P T(P, X) e^{iκ_k (t_P + d)} for each phase rate κ_k (out.size() == kappa.size()),
// at the receiver X with unit normal n_x. Multiply by ρ_X e^{iκ t_X} for the pixel's phasor.
void IndirectSum(std::span<const WallPatch> patches, const Eigen::Vector3d& x,
                 const Eigen::Vector3d& n_x, std::span<const double> kappa,
                 std::span<std::complex<double>> out);

// A multi-frequency camera's range from each frequency's wrapped phase: the wrap counts whose
// ranges agree best within [0, max_range_m), then the ranges averaged with weights f² (inverse
// phase-noise variance for equal phase noise). `phase` in [0, 2π).
double UnwrapRange(std::span<const double> frequency_hz, std::span<const double> phase,
                   double max_range_m);

}  // namespace etde
