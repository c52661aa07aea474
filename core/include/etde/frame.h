// One ToF frame in the camera frame (C): X forward, Y right, Z down (docs/conventions.md).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace etde {

// A measured point in metres, camera frame; invalid returns are NaN in x, y and z.
struct PointXYZI {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  float intensity = 0.0f;

  bool valid() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(z); }
};
static_assert(sizeof(PointXYZI) == 16, "PointXYZI is packed as four float32");

struct FrameMeta {
  std::uint64_t index = 0;                 // frame number in the recording or stream
  std::int64_t stamp_ns = 0;               // capture time; 0 when unknown
  bool has_stamp = false;                  // false when the source gave no stamp
  double odometer_m = 0.0;                 // travelled distance along the pipeline
  Eigen::Vector3d gravity{0.0, 0.0, 1.0};  // unit vector toward gravity, camera frame
};

// Points are row-major, width × height when organized (height == 1 when not).
// The vector is reused from frame to frame, so steady-state reading does not allocate.
struct Frame {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::vector<PointXYZI> points;
  FrameMeta meta;

  bool organized() const { return height > 1; }
  std::size_t size() const { return points.size(); }
  const PointXYZI& at(std::uint32_t row, std::uint32_t col) const {
    return points[static_cast<std::size_t>(row) * width + col];
  }
};

// Optical frame (x right, y down, z forward) to camera frame: X_C = z_O, Y_C = x_O, Z_C = y_O.
inline PointXYZI OpticalToCamera(const PointXYZI& p) {
  return {p.z, p.x, p.y, p.intensity};
}
inline PointXYZI CameraToOptical(const PointXYZI& p) {
  return {p.y, p.z, p.x, p.intensity};
}
inline Eigen::Vector3d OpticalToCamera(const Eigen::Vector3d& v) {
  return {v.z(), v.x(), v.y()};
}
inline Eigen::Vector3d CameraToOptical(const Eigen::Vector3d& v) {
  return {v.y(), v.z(), v.x()};
}

}  // namespace etde
