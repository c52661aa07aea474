// The elliptic-cylinder model of a straight pipe seen from the camera (§4.1): its geometry, the
// camera pose it gives, and the residual of a measured point under it (along the sensing ray,
// after RU-EPD, docs/glossary.md) with the expected range noise that weights it.
#pragma once

#include <Eigen/Core>

#include "etde/params.h"
#include "etde/pipe_pose.h"

namespace etde {

// A straight elliptic pipe relative to the camera. A camera point maps to the pipe frame as
// q = rotation·p_C + (0, offset); the pipe frame's X is the axis (forward), and the wall is
// q_yz^T·conic·q_yz = 1. Rotating the pipe frame about its axis (roll) does not change the
// geometry: the roll gauge is fixed separately (AlignRollTo, from gravity).
struct EllipticCylinder {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // lens centre (y, z) in the pipe frame
  Eigen::Matrix2d conic = Eigen::Matrix2d::Identity();
};

// Conic of the ellipse with semi-axes a (in direction psi = atan2(z, y)) and b.
Eigen::Matrix2d EllipseConic(double a, double b, double psi);
// Semi-axes a ≥ b and the direction psi of a, in (-π/2, π/2] (0 for a circle).
void EllipseAxes(const Eigen::Matrix2d& conic, double& a, double& b, double& psi);

// Range at which the ray from the lens along the unit camera direction `dir` meets the wall;
// NaN when the lens is outside the model or the ray runs parallel to the axis.
double RayCylinderRange(const EllipticCylinder& cylinder, const Eigen::Vector3d& dir);

// Rotates the pipe frame about its axis so that its Z points along `down_camera` projected
// perpendicular to the axis (docs/conventions.md: Z_S toward gravity). Returns false, leaving `out`
// untouched, when `down_camera` is within asin(min_sin) of the axis (roll unobservable).
bool AlignRollTo(const EllipticCylinder& in, const Eigen::Vector3d& down_camera, double min_sin,
                 EllipticCylinder& out);

// β of a roll-aligned cylinder: p_S = Rz(yaw)·Ry(pitch)·Rx(roll)·p_C + (0, dy, dz).
PipePose PoseFromCylinder(const EllipticCylinder& scs_cylinder);
EllipticCylinder CylinderFromPose(const PipePose& pose);

// A circular cylinder through `axis_point` along `axis_direction` (camera frame; flipped to point
// forward), its Z toward `down_camera` projected (camera Z, then Y, when that is degenerate).
EllipticCylinder CylinderFromAxis(const Eigen::Vector3d& axis_point,
                                  const Eigen::Vector3d& axis_direction, double radius,
                                  const Eigen::Vector3d& down_camera);

// Signed residual of camera point `p` under `cylinder`, in metres:
//  along_ray: measured range minus the range at which p's ray meets the wall (symmetric in the
//             range error, RU-EPD);
//  canonical: (q^T·conic·q − 1)·r0/2 with r0 the conic's mean radius (≈ radial error for a
//             circle, but asymmetric in the depth error; kept for comparison).
double PointResidual(const EllipticCylinder& cylinder, PoseResidual kind, const Eigen::Vector3d& p);

// Expected range noise of camera point `p` on the wall of `cylinder`, up to a constant factor:
// (t / 1 m)² / cos(incidence) at the model's wall point (range t) on p's ray, because the ToF
// amplitude falls as cos(incidence)/ρ² and the random range noise grows as 1/amplitude
// (docs/glossary.md). cos is floored at 0.05 (grazing). Weighting each along-ray residual by its
// inverse makes the least squares the maximum-likelihood fit under that noise (the near band's
// precise points are no longer swamped by the far band's grazing ones).
double RangeNoiseScale(const EllipticCylinder& cylinder, const Eigen::Vector3d& p);

}  // namespace etde
