#include "etde/elliptic_cylinder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "cylinder_residual.h"

namespace etde {

namespace {

using cylinder_residual::Conic;
using cylinder_residual::RayWallRange;
using cylinder_residual::Residual;

double NormalizeHalfTurn(double angle) {  // to (-π/2, π/2]
  constexpr double kPi = std::numbers::pi;
  while (angle <= -0.5 * kPi) angle += kPi;
  while (angle > 0.5 * kPi) angle -= kPi;
  return angle;
}

}  // namespace

Eigen::Matrix2d EllipseConic(double a, double b, double psi) {
  const Eigen::Matrix2d r = Eigen::Rotation2Dd(psi).toRotationMatrix();
  return r * Eigen::Vector2d(1.0 / (a * a), 1.0 / (b * b)).asDiagonal() * r.transpose();
}

void EllipseAxes(const Eigen::Matrix2d& conic, double& a, double& b, double& psi) {
  // conic = m·I + h·[[cos 2φ, sin 2φ], [sin 2φ, −cos 2φ]]: eigenvalues m ± h, and the smaller
  // one (the longer axis a) has its eigenvector at φ + π/2.
  const double m = 0.5 * (conic(0, 0) + conic(1, 1));
  const double d = 0.5 * (conic(0, 0) - conic(1, 1));
  const double h = std::hypot(d, conic(0, 1));
  a = 1.0 / std::sqrt(m - h);
  b = 1.0 / std::sqrt(m + h);
  psi = h > 1e-12 * m ? NormalizeHalfTurn(0.5 * std::atan2(conic(0, 1), d) + 0.5 * std::numbers::pi)
                      : 0.0;
}

double RayCylinderRange(const EllipticCylinder& cyl, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d w = cyl.rotation * dir;
  const Conic<double> q{cyl.conic(0, 0), cyl.conic(0, 1), cyl.conic(1, 1)};
  const double oy = cyl.offset.x(), oz = cyl.offset.y();
  const double c = cyl.offset.dot(cyl.conic * cyl.offset) - 1.0;
  if (!(c < 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return RayWallRange(q, oy, oz, c, w.y(), w.z());
}

double PointResidual(const EllipticCylinder& cyl, PoseResidual kind, const Eigen::Vector3d& p) {
  const double range = p.norm();
  const Eigen::Vector3d u = p / range;
  const double r1[3] = {cyl.rotation(1, 0), cyl.rotation(1, 1), cyl.rotation(1, 2)};
  const double r2[3] = {cyl.rotation(2, 0), cyl.rotation(2, 1), cyl.rotation(2, 2)};
  const Conic<double> q{cyl.conic(0, 0), cyl.conic(0, 1), cyl.conic(1, 1)};
  const double oy = cyl.offset.x(), oz = cyl.offset.y();
  const double c = cyl.offset.dot(cyl.conic * cyl.offset) - 1.0;
  const double r0 = 1.0 / std::sqrt(0.5 * (q.yy + q.zz));
  return Residual(kind, r1, r2, oy, oz, q, c, r0, u.x(), u.y(), u.z(), range);
}

double RangeNoiseScale(const EllipticCylinder& cyl, const Eigen::Vector3d& p) {
  // From the model's wall point on p's ray, not from p itself: a weight that grew as the
  // measured range shrank would favour the points with negative range errors (a bias).
  const Eigen::Vector3d u = p.normalized();
  double range = RayCylinderRange(cyl, u);
  if (!std::isfinite(range)) range = p.norm();
  const Eigen::Vector3d w = cyl.rotation * u;
  const Eigen::Vector2d wall = range * w.tail<2>() + cyl.offset;
  const Eigen::Vector2d normal = (cyl.conic * wall).normalized();  // the wall's normal in Y-Z
  const double cos_incidence = std::abs(normal.dot(w.tail<2>()));
  return range * range / std::max(cos_incidence, 0.05);
}

bool AlignRollTo(const EllipticCylinder& in, const Eigen::Vector3d& down_camera, double min_sin,
                 EllipticCylinder& out) {
  const Eigen::Vector3d v = in.rotation * down_camera;
  const double perp = std::hypot(v.y(), v.z());
  if (!(perp > min_sin * v.norm()) || !(perp > 0.0)) return false;
  // Rx(γ) with (cos γ, sin γ) = (v_z, v_y)/|v_yz| turns (v_y, v_z) onto (0, |v_yz|).
  const double c = v.z() / perp, s = v.y() / perp;
  Eigen::Matrix2d g;
  g << c, -s, s, c;
  Eigen::Matrix3d rx = Eigen::Matrix3d::Identity();
  rx.bottomRightCorner<2, 2>() = g;
  out.rotation = rx * in.rotation;
  out.offset = g * in.offset;
  out.conic = g * in.conic * g.transpose();
  return true;
}

PipePose PoseFromCylinder(const EllipticCylinder& cyl) {
  const Eigen::Matrix3d& r = cyl.rotation;  // Rz(yaw)·Ry(pitch)·Rx(roll), docs/conventions.md
  PipePose pose;
  pose.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  pose.yaw = std::atan2(r(1, 0), r(0, 0));
  pose.roll = std::atan2(r(2, 1), r(2, 2));
  pose.dy = cyl.offset.x();
  pose.dz = cyl.offset.y();
  double a = 0.0, b = 0.0, psi = 0.0;
  EllipseAxes(cyl.conic, a, b, psi);
  pose.d_max = 2.0 * a;
  pose.d_min = 2.0 * b;
  pose.ovality_angle = psi;
  return pose;
}

EllipticCylinder CylinderFromPose(const PipePose& pose) {
  EllipticCylinder cyl;
  cyl.rotation = pose.Rotation();
  cyl.offset = {pose.dy, pose.dz};
  cyl.conic = EllipseConic(0.5 * pose.d_max, 0.5 * pose.d_min, pose.ovality_angle);
  return cyl;
}

EllipticCylinder CylinderFromAxis(const Eigen::Vector3d& axis_point,
                                  const Eigen::Vector3d& axis_direction, double radius,
                                  const Eigen::Vector3d& down_camera) {
  Eigen::Vector3d ex = axis_direction.normalized();
  if (ex.x() < 0.0) ex = -ex;  // X_S points forward, the direction of travel
  Eigen::Vector3d ez = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& down : {down_camera, Eigen::Vector3d(Eigen::Vector3d::UnitZ()),
                                      Eigen::Vector3d(Eigen::Vector3d::UnitY())}) {
    const Eigen::Vector3d perp = down - down.dot(ex) * ex;
    if (down.allFinite() && perp.norm() > 0.1 * down.norm()) {
      ez = perp.normalized();
      break;
    }
  }
  const Eigen::Vector3d ey = ez.cross(ex);  // Y = Z × X
  EllipticCylinder cyl;
  cyl.rotation.row(0) = ex.transpose();
  cyl.rotation.row(1) = ey.transpose();
  cyl.rotation.row(2) = ez.transpose();
  cyl.offset = -(cyl.rotation * axis_point).tail<2>();
  cyl.conic = Eigen::Matrix2d::Identity() / (radius * radius);
  return cyl;
}

}  // namespace etde
