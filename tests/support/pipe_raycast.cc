#include "support/pipe_raycast.h"

#include <cmath>
#include <limits>
#include <random>

namespace etde::test {

namespace {

double Range(const PipePose& pose, const Eigen::Matrix3d& rotation, const Eigen::Vector3d& dir) {
  // In the SCS the lens is at (0, dy, dz) and the ray runs along R·dir. In the ellipse's own
  // axes (rotated by the ovality angle ψ): (y'/a)² + (z'/b)² = 1, a quadratic in the range t.
  const Eigen::Vector3d w = rotation * dir;
  const double c = std::cos(pose.ovality_angle), s = std::sin(pose.ovality_angle);
  const double a = 0.5 * pose.d_max, b = 0.5 * pose.d_min;
  const double oy = c * pose.dy + s * pose.dz, oz = -s * pose.dy + c * pose.dz;
  const double wy = c * w.y() + s * w.z(), wz = -s * w.y() + c * w.z();
  const double qa = wy * wy / (a * a) + wz * wz / (b * b);
  const double qb = 2.0 * (oy * wy / (a * a) + oz * wz / (b * b));
  const double qc = oy * oy / (a * a) + oz * oz / (b * b) - 1.0;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (qa <= 0.0 || disc < 0.0) return std::numeric_limits<double>::quiet_NaN();
  const double t = (-qb + std::sqrt(disc)) / (2.0 * qa);
  return t > 0.0 ? t : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

double StraightPipeRange(const PipePose& pose, const Eigen::Vector3d& dir) {
  return Range(pose, pose.Rotation(), dir);
}

void RenderStraightPipe(const CameraParams& camera, const PipePose& pose, const RaycastNoise& noise,
                        std::uint64_t seed, Frame& out) {
  const int w = camera.width, h = camera.height;
  out.width = static_cast<std::uint32_t>(w);
  out.height = static_cast<std::uint32_t>(h);
  if (out.points.size() != static_cast<std::size_t>(w) * h) out.points.resize(std::size_t(w) * h);
  const double fx = 0.5 * w / std::tan(0.5 * camera.hfov);
  const double fy = 0.5 * h / std::tan(0.5 * camera.vfov);
  const Eigen::Matrix3d rotation = pose.Rotation();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      // Optical (x right, y down, z forward) → camera: X_C = z_O, Y_C = x_O, Z_C = y_O.
      const Eigen::Vector3d dir =
          Eigen::Vector3d(1.0, (col + 0.5 - 0.5 * w) / fx, (row + 0.5 - 0.5 * h) / fy).normalized();
      double range = Range(pose, rotation, dir);
      const double n = gauss(rng), u1 = uniform(rng), u2 = uniform(rng);
      range += (noise.sigma0_m + noise.sigma2_m * range * range) * n;
      if (u1 < noise.flying_fraction) range *= 0.5 + 0.45 * u2;
      PointXYZI& p = out.points[static_cast<std::size_t>(row) * w + col];
      const bool dropout = u1 >= 1.0 - noise.dropout_fraction;
      const bool valid = std::isfinite(range) && range >= camera.min_range_m &&
                         range <= camera.max_range_m && !dropout;
      if (!valid) {
        p = {nan, nan, nan, 0.0f};
        continue;
      }
      p.x = static_cast<float>(range * dir.x());
      p.y = static_cast<float>(range * dir.y());
      p.z = static_cast<float>(range * dir.z());
      p.intensity = static_cast<float>(1.0 / (range * range));
    }
  }
  out.meta.gravity = pose.Rotation().transpose() * Eigen::Vector3d::UnitZ();
}

}  // namespace etde::test
