#include "etde/circle_fit.h"

#include <Eigen/Dense>
#include <cmath>

namespace etde {

std::optional<Circle2d> FitCircleKasa(std::span<const Eigen::Vector2d> points) {
  if (points.size() < 3) return std::nullopt;
  // Centre and scale the data first so the normal equations stay well conditioned.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector2d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double scale = 0.0;
  for (const Eigen::Vector2d& p : points) scale = std::max(scale, (p - mean).norm());
  if (!(scale > 0.0)) return std::nullopt;

  // Unknowns (D, E, F) of x² + y² + D x + E y + F = 0 in the normalised coordinates.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  for (const Eigen::Vector2d& p : points) {
    const Eigen::Vector2d q = (p - mean) / scale;
    const Eigen::Vector3d row(q.x(), q.y(), 1.0);
    ata += row * row.transpose();
    atb -= row * q.squaredNorm();
  }
  // Collinear points make the system singular: refuse rather than return a huge circle.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(ata);
  if (!(eig.eigenvalues()(0) > 1e-10 * eig.eigenvalues()(2))) return std::nullopt;
  const Eigen::Vector3d sol = ata.ldlt().solve(atb);
  const Eigen::Vector2d centre(-0.5 * sol(0), -0.5 * sol(1));
  const double r2 = centre.squaredNorm() - sol(2);
  if (!(r2 > 0.0)) return std::nullopt;
  return Circle2d{mean + scale * centre, scale * std::sqrt(r2)};
}

}  // namespace etde
