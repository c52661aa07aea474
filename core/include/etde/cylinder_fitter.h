// The Levenberg–Marquardt fit of the elliptic-cylinder model to the band samples (§4.1 with the
// SPPE scheme, the paper's [17]). A fixed-size ceres::TinySolver with analytic derivatives and
// fixed-size buffers: no allocation per solve.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>

#include "etde/band_sampling.h"
#include "etde/elliptic_cylinder.h"
#include "etde/params.h"

namespace etde {

// Derivatives of PointResidual(model, kind, p) with respect to the fit's 7 parameters about
// `model` (see CylinderFitter): r0, k1, k2 (conic = r0⁻²·[[1+k1, k2], [k2, 1−k1]]), the tilts
// t_y, t_z (rotation = Rz(t_z)·Ry(t_y)·model.rotation, at t = 0), the offset (y, z). These are
// the analytic derivatives the solver uses (cylinder_fitter.cc), exposed so that they can be
// checked. All zero where the ray misses the model.
std::array<double, 7> PointResidualJacobian(const EllipticCylinder& model, PoseResidual kind,
                                            const Eigen::Vector3d& p);
// The same derivatives by automatic differentiation (ceres::Jet) of the templated residual: the
// reference the analytic Jacobian is tested against (the solver itself uses the analytic one).
std::array<double, 7> PointResidualJacobianAutoDiff(const EllipticCylinder& model,
                                                    PoseResidual kind, const Eigen::Vector3d& p);

struct CylinderFitSummary {
  bool converged = false;
  int iterations = 0;
  double final_cost = 0.0;  // ½ Σ w·r², m²
};

// Levenberg–Marquardt fit of an EllipticCylinder to up to `capacity` weighted points.
// Parameters (7): r0, k1, k2 with conic = r0⁻²·[[1+k1, k2], [k2, 1−k1]] — linear in the ovality,
// so a near-circular pipe (k → 0) leaves no ill-conditioned orientation angle; two small axis
// tilts about the start frame's Y and Z; the lens offset (y, z). The roll about the axis is not a
// parameter (it is a gauge freedom of the geometry, fixed afterwards from gravity).
class CylinderFitter {
 public:
  // Picks the smallest fixed solver size (64, 128 or 256 residuals) that holds `capacity`.
  static std::unique_ptr<CylinderFitter> Create(int capacity);
  virtual ~CylinderFitter() = default;

  virtual int capacity() const = 0;
  // Loads the samples (all weights 1). Never allocates.
  virtual void SetPoints(const SampleSet& samples) = 0;
  virtual void SetWeight(int i, double weight) = 0;
  // Refines `model` in place (the start frame is model.rotation). Never allocates.
  virtual CylinderFitSummary Fit(PoseResidual kind, int max_iterations,
                                 EllipticCylinder& model) = 0;
  // Unweighted residual of every loaded point under `model` into out[0..count).
  virtual void Residuals(const EllipticCylinder& model, PoseResidual kind, double* out) const = 0;
};

}  // namespace etde
