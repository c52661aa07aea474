#include "etde/branch_fit.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace etde {

bool BranchRayResidual(double x, double w, double range, const Circle2d& cylinder, double t0,
                       BranchResidual& out) {
  if (!(range > 0.0)) return false;
  // The unit ray d = p/|p| projected on the plane: D = (x, w)/t. The ray meets the cylinder
  // where |t D − c|² = r²: A t² − 2 (D·c) t + |c|² − r² = 0; the branch wall is seen from
  // inside, so the point is the exit, the larger root.
  const Eigen::Vector2d d(x / range, w / range);
  const Eigen::Vector2d& c = cylinder.centre;
  const double r = cylinder.radius;
  const double a = d.squaredNorm();
  const double b = d.dot(c);
  const double disc = b * b - a * (c.squaredNorm() - r * r);
  if (!(a > 0.0) || !(disc > 0.0)) return false;
  const double root = std::sqrt(disc);
  const double t = (b + root) / a;
  // Implicit differentiation of F(t; c, r) = 0: ∂F/∂t = 2 D·(tD − c) = 2 √disc,
  // ∂F/∂c = −2 (tD − c), ∂F/∂r = −2 r; the residual is range − t.
  const Eigen::Vector2d n = t * d - c;  // r × the wall's outward normal at the model point
  out.residual = range - t;
  out.jacobian[0] = -n.x() / root;
  out.jacobian[1] = -n.y() / root;
  out.jacobian[2] = -r / root;
  // cos(incidence) = |d·n̂| = √disc / r (d is a unit 3-D ray; n̂ lies in the plane).
  out.sigma = (t / t0) * (t / t0) * r / root;
  return true;
}

std::optional<Circle2d> FitBranchAlongRay(const ScsCloud& points, const CBands& bands, int lower,
                                          int upper, double theta, const Circle2d& seed,
                                          const BranchFitOptions& options) {
  const double cos_t = std::cos(theta), sin_t = std::sin(theta);
  const int span = bands.Wrap(upper - lower) + 1;
  const double t0 = seed.centre.norm();
  if (!(seed.radius > 0.0) || !(t0 > 0.0)) return std::nullopt;
  Circle2d model = seed;
  double gate = options.first_gate_m;
  for (int step = 0; step < options.iterations; ++step) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    double sum_z2 = 0.0;
    int used = 0;
    for (const ScsPoint& p : points) {
      const int band = bands.IndexOf(std::atan2(p.z, p.y));
      if (band < 0 || bands.Wrap(band - lower) >= span) continue;
      const double w = -p.y * sin_t + p.z * cos_t;
      const double range = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
      BranchResidual res;
      if (!BranchRayResidual(p.x, w, range, model, t0, res)) continue;
      const double z = res.residual / res.sigma;  // normalised residual
      if (!(std::abs(z) <= gate)) continue;
      const Eigen::Vector3d j =
          Eigen::Vector3d(res.jacobian[0], res.jacobian[1], res.jacobian[2]) / res.sigma;
      normal.noalias() += j * j.transpose();
      gradient.noalias() += j * z;
      sum_z2 += z * z;
      ++used;
    }
    if (used < options.min_points) return std::nullopt;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return std::nullopt;
    const Eigen::Vector3d delta = ldlt.solve(-gradient);
    model.centre += delta.head<2>();
    model.radius += delta.z();
    if (!(model.radius > 0.5 * seed.radius && model.radius < 2.0 * seed.radius)) {
      return std::nullopt;
    }
    gate = options.gate_sigma * std::sqrt(sum_z2 / used);
    if (delta.norm() < 1e-6) break;
  }
  return model;
}

}  // namespace etde
