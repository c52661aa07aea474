#include "support/feature_clouds.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "etde/point_skip.h"

namespace etde::test {

void TubeScene::AddSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  Tube t;
  t.a = a;
  t.b = b;
  t.radius = radius;
  tubes_.push_back(t);
}

void TubeScene::AddArc(const Eigen::Vector3d& centre, const Eigen::Vector3d& start_dir,
                       const Eigen::Vector3d& tangent, double arc_radius, double angle,
                       double radius) {
  Tube t;
  t.arc = true;
  t.a = centre;
  t.e1 = start_dir.normalized();
  t.e2 = tangent.normalized();
  t.arc_radius = arc_radius;
  t.angle = angle;
  t.radius = radius;
  tubes_.push_back(t);
}

double TubeScene::TubeDistance(const Tube& t, const Eigen::Vector3d& p,
                               Eigen::Vector3d* closest) const {
  if (!t.arc) {
    const Eigen::Vector3d v = t.b - t.a;
    const double s = std::clamp((p - t.a).dot(v) / v.squaredNorm(), 0.0, 1.0);
    *closest = t.a + s * v;
    return (p - *closest).norm();
  }
  const Eigen::Vector3d q = p - t.a;
  const double a = q.dot(t.e1), b = q.dot(t.e2);
  const double phi = std::atan2(b, a);
  if (phi >= 0.0 && phi <= t.angle && std::hypot(a, b) > 0.0) {
    const double h = std::hypot(a, b);
    *closest = t.a + t.arc_radius * (a * t.e1 + b * t.e2) / h;
    return (p - *closest).norm();
  }
  // Outside the arc's angular range the nearest arc point is an end point.
  const Eigen::Vector3d s0 = t.a + t.arc_radius * t.e1;
  const Eigen::Vector3d s1 =
      t.a + t.arc_radius * (std::cos(t.angle) * t.e1 + std::sin(t.angle) * t.e2);
  const double d0 = (p - s0).norm(), d1 = (p - s1).norm();
  *closest = d0 < d1 ? s0 : s1;
  return std::min(d0, d1);
}

double TubeScene::Distance(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const {
  double best = INFINITY;
  Eigen::Vector3d best_closest = Eigen::Vector3d::Zero();
  for (const Tube& t : tubes_) {
    Eigen::Vector3d c;
    const double d = TubeDistance(t, p, &c) - t.radius;
    if (d < best) {
      best = d;
      best_closest = c;
    }
  }
  if (normal != nullptr) *normal = (p - best_closest).normalized();
  return best;
}

double TubeScene::Cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double max_range,
                       Eigen::Vector3d* normal) const {
  // Start at the ray's exit from the first (convex, finite) tube: the ray is inside the union up
  // to there, so the wall hit is not before it. This skips the slow convergence of sphere
  // tracing along grazing straight walls.
  double t = 0.0;
  const Tube& first = tubes_.front();
  {
    const Eigen::Vector3d axis = (first.b - first.a).normalized();
    const double length = (first.b - first.a).norm();
    const Eigen::Vector3d w = o - first.a;
    const Eigen::Vector3d wp = w - w.dot(axis) * axis;
    const Eigen::Vector3d dp = d - d.dot(axis) * axis;
    const double qa = dp.squaredNorm(), qb = 2.0 * wp.dot(dp),
                 qc = wp.squaredNorm() - first.radius * first.radius;
    double exit = INFINITY;
    if (qa > 1e-15) exit = (-qb + std::sqrt(std::max(0.0, qb * qb - 4.0 * qa * qc))) / (2.0 * qa);
    const double along = d.dot(axis);
    if (along > 0.0) exit = std::min(exit, (length - w.dot(axis)) / along);
    if (std::isfinite(exit)) t = std::max(0.0, exit * (1.0 - 1e-9));
  }
  // Sphere tracing: −Distance is the radius of a ball around the point inside the union.
  for (int i = 0; i < 20000 && t <= max_range; ++i) {
    const double f = Distance(o + t * d, nullptr);
    if (f > -1e-8) {
      Distance(o + t * d, normal);
      return t;
    }
    t += -f;
  }
  return NAN;
}

TubeScene MakeElbowScene(const ElbowGeometry& g) {
  TubeScene s;
  const Eigen::Vector3d x_axis = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e(0.0, std::cos(g.theta), std::sin(g.theta));
  const Eigen::Vector3d start(g.start_x, 0.0, 0.0);
  s.AddSegment(Eigen::Vector3d(-1.0, 0.0, 0.0), start, g.pipe_radius);
  const Eigen::Vector3d centre = start + g.bend_radius * e;  // O_E
  s.AddArc(centre, -e, x_axis, g.bend_radius, g.bend_angle, g.pipe_radius);
  const Eigen::Vector3d end =
      centre + g.bend_radius * (-std::cos(g.bend_angle) * e + std::sin(g.bend_angle) * x_axis);
  const Eigen::Vector3d dir = std::sin(g.bend_angle) * e + std::cos(g.bend_angle) * x_axis;
  s.AddSegment(end, end + g.following_length * dir, g.pipe_radius);
  return s;
}

TubeScene MakeTeeScene(const TeeGeometry& g) {
  TubeScene s;
  s.AddSegment(Eigen::Vector3d(-1.0, 0.0, 0.0), Eigen::Vector3d(40.0, 0.0, 0.0), g.main_radius);
  const Eigen::Vector3d axis_point(g.start_x + g.branch_radius, 0.0, 0.0);
  const Eigen::Vector3d b(0.0, std::cos(g.theta), std::sin(g.theta));
  s.AddSegment(axis_point, axis_point + g.branch_length * b, g.branch_radius);
  return s;
}

void RenderScene(const TubeScene& scene, const CameraParams& camera, const PipePose& pose,
                 Frame& out, double range_sigma_m, std::uint64_t seed) {
  const int w = camera.width, h = camera.height;
  out.width = static_cast<std::uint32_t>(w);
  out.height = static_cast<std::uint32_t>(h);
  out.points.assign(static_cast<std::size_t>(w) * h, PointXYZI{});
  const double fx = 0.5 * w / std::tan(0.5 * camera.hfov);
  const double fy = 0.5 * h / std::tan(0.5 * camera.vfov);
  const Eigen::Matrix3d rotation = pose.Rotation();
  const Eigen::Vector3d origin = pose.Translation();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      const Eigen::Vector3d dir =
          Eigen::Vector3d(1.0, (col + 0.5 - 0.5 * w) / fx, (row + 0.5 - 0.5 * h) / fy).normalized();
      Eigen::Vector3d normal;
      const Eigen::Vector3d dir_s = rotation * dir;
      double range = scene.Cast(origin, dir_s, camera.max_range_m, &normal);
      PointXYZI& p = out.points[static_cast<std::size_t>(row) * w + col];
      if (!(range >= camera.min_range_m && range <= camera.max_range_m)) {
        p = PointXYZI{NAN, NAN, NAN, 0.0f};
        continue;
      }
      const double intensity = std::abs(normal.dot(dir_s)) / (range * range);
      if (range_sigma_m > 0.0) range += range_sigma_m * gauss(rng);
      p.x = static_cast<float>(range * dir.x());
      p.y = static_cast<float>(range * dir.y());
      p.z = static_cast<float>(range * dir.z());
      p.intensity = static_cast<float>(intensity);
    }
  }
}

void MakeWorkItems(const Frame& frame, const PipeSection& pipe, const Params& params,
                   ElbowWorkItem& elbow, TeeWorkItem& tee) {
  const std::size_t capacity = frame.size() + 1;
  elbow.points.Reserve(capacity);
  tee.points.Reserve(capacity);
  elbow.points.Clear();
  tee.points.Clear();
  WorkItemHeader header;
  header.frame_index = frame.meta.index;
  header.odometer_m = frame.meta.odometer_m;
  header.pose_ok = true;
  header.pipe = pipe;
  elbow.header = header;
  tee.header = header;
  // The core's one definition of which points N_p keeps (§5).
  ForEachSkippedPoint(frame, params.point_skip, [&](const PointXYZI& p) {
    if (!p.valid() || !(p.x >= params.bands.etde_near_m && p.x < params.bands.etde_far_m)) return;
    const ScsPoint s{p.x, p.y, p.z, p.intensity};
    elbow.points.Push(s);
    const double rho = std::hypot(static_cast<double>(p.y), static_cast<double>(p.z));
    if (rho > pipe.WallRadius(std::atan2(p.z, p.y)) + params.detection.wall_margin_m)
      tee.points.Push(s);
  });
}

PipePose AxisPose(double r) {
  PipePose pose;
  pose.d_max = pose.d_min = 2.0 * r;
  return pose;
}

}  // namespace etde::test
