// One frame through EtdePipeline from a downstream project: a noise-free ray cast of a
// straight circular pipe (inner diameter 0.5 m) with the camera off-axis and tilted; the
// report must give back that pose (the closed-form expectation) and a straight pipe.
#include <etde/pipeline.h>

#include <cmath>
#include <cstdio>
#include <limits>

namespace {

// Range along the unit camera-frame ray `dir` to the wall of the circular pipe of `pose`.
double WallRange(const etde::PipePose& pose, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d w = pose.Rotation() * dir;  // in the SCS; the lens at (0, dy, dz)
  const double r = 0.5 * pose.d_max;
  const double qa = w.y() * w.y() + w.z() * w.z();
  const double qb = 2.0 * (pose.dy * w.y() + pose.dz * w.z());
  const double qc = pose.dy * pose.dy + pose.dz * pose.dz - r * r;
  if (qa <= 0.0) return std::numeric_limits<double>::quiet_NaN();
  return (-qb + std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
}

bool Near(const char* what, double got, double want, double tolerance) {
  const bool ok = std::abs(got - want) <= tolerance;
  std::printf("%-6s %+.6f (expected %+.6f, tolerance %.0e)%s\n", what, got, want, tolerance,
              ok ? "" : "  WRONG");
  return ok;
}

}  // namespace

int main() {
  const etde::Params params;  // the paper's defaults (Table 4, §6.1)
  etde::PipePose truth;
  truth.d_max = truth.d_min = 0.5;
  truth.pitch = 0.03;
  truth.yaw = -0.02;
  truth.dy = 0.02;
  truth.dz = -0.015;

  const etde::CameraParams& camera = params.camera;
  etde::Frame frame;
  frame.width = static_cast<std::uint32_t>(camera.width);
  frame.height = static_cast<std::uint32_t>(camera.height);
  frame.points.resize(static_cast<std::size_t>(camera.width) * camera.height);
  const double fx = 0.5 * camera.width / std::tan(0.5 * camera.hfov);
  const double fy = 0.5 * camera.height / std::tan(0.5 * camera.vfov);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int row = 0; row < camera.height; ++row) {
    for (int col = 0; col < camera.width; ++col) {
      const Eigen::Vector3d dir = Eigen::Vector3d(1.0, (col + 0.5 - 0.5 * camera.width) / fx,
                                                  (row + 0.5 - 0.5 * camera.height) / fy)
                                      .normalized();
      const double range = WallRange(truth, dir);
      etde::PointXYZI& p = frame.points[static_cast<std::size_t>(row) * camera.width + col];
      if (!(range >= camera.min_range_m && range <= camera.max_range_m)) {
        p = {nan, nan, nan, 0.0f};
        continue;
      }
      p = {static_cast<float>(range * dir.x()), static_cast<float>(range * dir.y()),
           static_cast<float>(range * dir.z()), static_cast<float>(1.0 / (range * range))};
    }
  }
  frame.meta.gravity = truth.Rotation().transpose() * Eigen::Vector3d::UnitZ();

  etde::EtdePipeline pipeline(params);
  const etde::FrameReport& report = pipeline.Process(frame);
  std::printf("pose status %s, pipe type %d\n",
              std::string(etde::ToString(report.pose.status)).c_str(),
              static_cast<int>(report.pipe_type));
  if (!report.pose.ok()) return 1;
  const etde::PipePose& got = report.pose.pose;
  bool ok = report.pipe_type == etde::PipeType::kStraight;
  ok &= Near("D_max", got.d_max, truth.d_max, 2e-3);
  ok &= Near("D_min", got.d_min, truth.d_min, 2e-3);
  ok &= Near("pitch", got.pitch, truth.pitch, 2e-3);
  ok &= Near("yaw", got.yaw, truth.yaw, 2e-3);
  ok &= Near("dy", got.dy, truth.dy, 2e-3);
  ok &= Near("dz", got.dz, truth.dz, 2e-3);
  std::puts(ok ? "downstream: ok" : "downstream: FAILED");
  return ok ? 0 : 1;
}
