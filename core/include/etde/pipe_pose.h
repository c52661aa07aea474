// β = (D_max, D_min, roll, pitch, yaw, dy, dz): the camera pose in the straight pipe's SCS and
// the elliptic cross-section (§4.1, docs/conventions.md "Pose").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string_view>

namespace etde {

struct PipePose {
  double d_max = 0.0;  // inner diameters, metres
  double d_min = 0.0;
  double roll = 0.0;  // radians; p_S = Rz(yaw)·Ry(pitch)·Rx(roll)·p_C + (0, dy, dz)
  double pitch = 0.0;
  double yaw = 0.0;
  double dy = 0.0;  // lens centre off the pipe axis, metres (SCS)
  double dz = 0.0;
  // Direction of the D_max axis in the SCS Y-Z plane, atan2(z, y), radians in (-π/2, π/2].
  double ovality_angle = 0.0;

  // Camera-to-SCS rotation Rz(yaw)·Ry(pitch)·Rx(roll).
  Eigen::Matrix3d Rotation() const {
    return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  }
  Eigen::Vector3d Translation() const { return {0.0, dy, dz}; }
  // Radius of the elliptic wall at direction atan2(z_S, y_S) = `theta` in the SCS Y-Z plane.
  double WallRadius(double theta) const;
};

enum class PoseStatus : std::uint8_t {
  kOk = 0,
  kTooFewPoints,         // the bands held fewer valid points than the fit needs
  kNoConvergence,        // Levenberg–Marquardt did not converge
  kImplausibleDiameter,  // diameter or ovality outside the configured range
  kTooManyOutliers,      // fewer inliers than pose.min_inliers after rejection
  kNoGravity,            // gravity vector missing or parallel to the pipe axis: roll unknown
};
std::string_view ToString(PoseStatus status);

struct PoseResult {
  PoseStatus status = PoseStatus::kTooFewPoints;
  PipePose pose;
  int num_sampled = 0;  // points the sampling selected
  int num_inliers = 0;  // points kept after outlier rejection
  int iterations = 0;
  double rms_residual_m = 0.0;

  bool ok() const { return status == PoseStatus::kOk; }
};

}  // namespace etde
