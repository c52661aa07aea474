// §4.4.2 refined: the tee branch's radius r_B and axis by Gauss–Newton on the along-ray residual.
// The paper's circumcircle of three C-band points is exact without noise, but range noise on
// the branch wall, seen at grazing incidence, scatters it and biases any circle fitted to the
// points projected on the X_T–Z_T plane (docs/results.md, "Feature tracker (issue 11)"). Here
// the branch is the cylinder of radius r_B whose axis runs along b = (0, cos θ_T, sin θ_T)
// through (x_c, w_c) of that plane (w = −y sin θ_T + z cos θ_T), and a point's residual is its
// measured range minus the range at which its ray from the lens leaves the cylinder: unbiased
// under range noise along the ray by construction. Each residual is weighted by the inverse of
// its expected range noise σ ∝ t²/cos(incidence) under the current model (the ToF amplitude
// model, as in the pose fit's along-ray residual; docs/glossary.md), which also keeps grazing
// rays, whose range is ill-conditioned, from dominating.
#pragma once

#include <optional>

#include "etde/circumcircle.h"
#include "etde/scs_cloud.h"
#include "etde/tee_bands.h"

namespace etde {

// One point's along-ray residual under the cylinder (centre (x_c, w_c), radius r): the measured
// range minus the model's exit range, its derivatives by (x_c, w_c, r), and the expected noise
// scale σ = (t/t0)²/cos(incidence). False when the ray misses the cylinder (the limit of a
// grazing ray, σ → ∞). (x, w): the point projected on the X_T–Z_T plane; the lens is the origin.
struct BranchResidual {
  double residual = 0.0;
  double jacobian[3] = {0.0, 0.0, 0.0};
  double sigma = 0.0;
};
bool BranchRayResidual(double x, double w, double range, const Circle2d& cylinder, double t0,
                       BranchResidual& out);

// Refines `seed` on the points of C-bands lower..upper (the run §4.4.2 takes its end points
// from). nullopt when fewer than `min_points` are within the gate, the normal equations are
// singular or the radius leaves (0.5, 2) × the seed's. Deterministic and allocation-free.
struct BranchFitOptions {
  int iterations = 8;          // Gauss–Newton steps at most (fewer once a step is below 1 µm)
  double gate_sigma = 3.0;     // points beyond this many weighted rms residuals are left out
  double first_gate_m = 0.03;  // the first step's gate on the seed's normalised residuals
  int min_points = 12;
};
std::optional<Circle2d> FitBranchAlongRay(const ScsCloud& points, const CBands& bands, int lower,
                                          int upper, double theta, const Circle2d& seed,
                                          const BranchFitOptions& options);

}  // namespace etde
