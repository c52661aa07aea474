#include "etde/sim/simulator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "etde/sim/pipeline_geometry.h"
#include "etde/sim/rng.h"
#include "etde/sim/scenario.h"

namespace etde::sim {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kNoRange = std::numeric_limits<float>::infinity();
constexpr std::uint64_t kAuxStream = 0x6A09E667F3BCC909ull;  // odometer and IMU noise

double Wobble(double amplitude, double wavelength, double phase, double s) {
  return amplitude * std::sin(2.0 * std::numbers::pi * s / wavelength + phase);
}

Eigen::Matrix3d ZyxRotation(double yaw, double pitch, double roll) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

bool IsRun(SegmentKind kind) {
  return kind == SegmentKind::kStraight || kind == SegmentKind::kTee;
}

}  // namespace

struct Simulator::Impl {
  Scenario scenario;
  CameraParams camera;
  std::uint64_t seed = 0;
  PipelineGeometry geometry;
  std::vector<Eigen::Vector3d> rays;    // unit pixel rays, camera frame, row-major
  std::vector<double> odometer_before;  // wheel path length at each segment's start
  std::vector<double> odometer_factor;  // wheel path per centreline metre in each segment
  // Per-frame scratch (Render is const but reuses these).
  mutable RayContext context;
  mutable std::vector<float> range;
  mutable std::vector<float> amplitude;
  mutable std::vector<float> concavity;
  mutable std::vector<float> cos_incidence;

  Impl(const Scenario& s, const CameraParams& c, std::uint64_t sd)
      : scenario(s), camera(c), seed(sd), geometry(s) {}

  struct Pose {
    CentrelinePoint centre;
    double roll = 0, pitch = 0, yaw = 0, dy = 0, dz = 0;  // relative to the transported frame
    Eigen::Vector3d position;
    Eigen::Matrix3d rotation;  // camera → world
  };

  Pose PoseAt(double station) const {
    const TrajectorySpec& t = scenario.trajectory;
    Pose p;
    p.centre = geometry.At(station);
    p.roll = t.roll + t.roll_rate * station;
    p.pitch = Wobble(t.pitch_amplitude, t.pitch_wavelength_m, t.pitch_phase, station);
    p.yaw = Wobble(t.yaw_amplitude, t.yaw_wavelength_m, t.yaw_phase, station);
    p.dy = t.dy_offset_m + Wobble(t.dy_amplitude_m, t.dy_wavelength_m, t.dy_phase, station);
    p.dz = t.dz_offset_m + Wobble(t.dz_amplitude_m, t.dz_wavelength_m, t.dz_phase, station);
    p.rotation = p.centre.transport * ZyxRotation(p.yaw, p.pitch, p.roll);
    p.position = p.centre.position + p.centre.transport * Eigen::Vector3d(0.0, p.dy, p.dz);
    return p;
  }

  void PrepareOdometer() {
    const auto& segs = geometry.segments();
    const double r = scenario.pipe.MeanRadius();
    double total = 0.0;
    for (const PlacedSegment& seg : segs) {
      double factor = 1.0;
      if (seg.spec.kind == SegmentKind::kElbow && scenario.odometer.elbow_path) {
        // The wheel touches the wall at radius r from the axis; on the bend's inside it rolls
        // the shorter arc R − r, on the outside R + r (§6.2: odometer through the elbow depends
        // on the entry roll).
        const double mid = seg.start_station + 0.5 * seg.length;
        const double roll = scenario.trajectory.roll + scenario.trajectory.roll_rate * mid;
        const double wheel = scenario.odometer.wheel_angle + roll;
        const Eigen::Vector3d& d = seg.bend_direction;
        const double bend = std::atan2(d.dot(seg.transport.col(2)), d.dot(seg.transport.col(1)));
        factor = 1.0 - r / seg.spec.bend_radius_m * std::cos(wheel - bend);
      }
      odometer_before.push_back(total);
      odometer_factor.push_back(factor);
      total += factor * seg.length;
    }
  }

  double WheelPath(double station) const {
    const int j = geometry.SegmentAt(station);
    const PlacedSegment& seg = geometry.segments()[j];
    return odometer_before[j] +
           odometer_factor[j] * std::clamp(station - seg.start_station, 0.0, seg.length);
  }

  void FillTruth(double station, std::uint64_t frame_index, const Pose& pose,
                 FrameTruth& truth) const {
    const auto& segs = geometry.segments();
    const int j = pose.centre.segment;
    const PlacedSegment& seg = segs[j];
    truth.frame_index = frame_index;
    truth.station_m = station;
    truth.time_s = station / scenario.trajectory.speed_m_s;
    truth.segment_index = j;
    truth.features.clear();

    // The SCS the pose is given in: the straight's (a tee's run is straight), or inside an
    // elbow the SCS of the local centreline tangent at the camera's station.
    Eigen::Matrix3d scs;
    Eigen::Vector3d axis_point;
    if (IsRun(seg.spec.kind)) {
      scs = seg.scs;
      axis_point = seg.start;
    } else {
      scs = PipelineGeometry::ScsAxes(pose.centre.transport.col(0), pose.centre.transport.col(2));
      axis_point = pose.centre.position;
    }
    const Eigen::Matrix3d r_cs = scs.transpose() * pose.rotation;
    const Eigen::Vector3d rel = scs.transpose() * (pose.position - axis_point);
    PipePose& beta = truth.pose;
    beta.d_max = scenario.pipe.d_max_m;
    beta.d_min = scenario.pipe.d_min_m;
    beta.ovality_angle = scenario.pipe.ovality_angle;
    // R = Rz(yaw)·Ry(pitch)·Rx(roll): R20 = −sin(pitch), R10/R00 = tan(yaw), R21/R22 = tan(roll).
    beta.pitch = std::asin(std::clamp(-r_cs(2, 0), -1.0, 1.0));
    beta.yaw = std::atan2(r_cs(1, 0), r_cs(0, 0));
    beta.roll = std::atan2(r_cs(2, 1), r_cs(2, 2));
    beta.dy = rel.y();
    beta.dz = rel.z();

    truth.in_straight = seg.spec.kind != SegmentKind::kElbow;  // tees: see below
    const Eigen::Vector3d x_s = scs.col(0);
    const Eigen::Vector3d y_s = scs.col(1);
    const Eigen::Vector3d z_s = scs.col(2);
    const double lookahead = scenario.truth.lookahead_m;
    if (!IsRun(seg.spec.kind)) {
      // Inside an elbow: that elbow, distance = −(arc length travelled into it).
      FeatureTruth f;
      f.kind = FeatureKind::kElbow;
      f.segment_index = j;
      f.distance_m = seg.start_station - station;
      f.theta = seg.spec.direction;
      f.radius_m = seg.spec.bend_radius_m;
      f.length_m = seg.length;
      f.start_station_m = seg.start_station;
      truth.features.push_back(f);
      return;
    }
    // The straight run the camera is in: contiguous straights and tees share one axis.
    int first = j;
    while (first > 0 && IsRun(segs[first - 1].spec.kind)) --first;
    int last = j;
    while (last + 1 < static_cast<int>(segs.size()) && IsRun(segs[last + 1].spec.kind)) ++last;
    for (int k = first; k <= last; ++k) {
      const PlacedSegment& tee = segs[k];
      if (tee.spec.kind != SegmentKind::kTee) continue;
      const double r_b = tee.spec.branch_radius_m;
      const double o_t_local = tee.spec.branch_offset_m - r_b;  // O_T: aligned with the near wall
      const Eigen::Vector3d o_t = tee.start + o_t_local * tee.scs.col(0);
      FeatureTruth f;
      f.kind = FeatureKind::kTee;
      f.segment_index = k;
      f.distance_m = (o_t - pose.position).dot(x_s);
      const Eigen::Vector3d branch = tee.scs * tee.branch_axis;
      f.theta = std::atan2(branch.dot(z_s), branch.dot(y_s));
      f.radius_m = r_b;
      f.length_m = 2.0 * r_b;
      f.start_station_m = tee.start_station + o_t_local;
      if (station >= f.start_station_m && station <= f.start_station_m + f.length_m) {
        truth.in_straight = false;
      }
      if (f.distance_m >= -f.length_m && f.distance_m <= lookahead) truth.features.push_back(f);
    }
    if (last + 1 < static_cast<int>(segs.size())) {
      const PlacedSegment& elbow = segs[last + 1];  // its start S_E lies on this run's axis
      FeatureTruth f;
      f.kind = FeatureKind::kElbow;
      f.segment_index = last + 1;
      f.distance_m = (elbow.start - pose.position).dot(x_s);
      const Eigen::Vector3d& d = elbow.bend_direction;
      f.theta = std::atan2(d.dot(z_s), d.dot(y_s));
      f.radius_m = elbow.spec.bend_radius_m;
      f.length_m = elbow.length;
      f.start_station_m = elbow.start_station;
      if (f.distance_m <= lookahead) truth.features.push_back(f);
    }
    std::sort(
        truth.features.begin(), truth.features.end(),
        [](const FeatureTruth& a, const FeatureTruth& b) { return a.distance_m < b.distance_m; });
  }

  // Odometer and gravity of frame k: noise from their own stream so they do not depend on the
  // pixel noise (or on the frame size).
  void FillMeta(double station, std::uint64_t frame_index, const Pose& pose, FrameMeta& meta,
                FrameTruth& truth) const {
    Rng aux(seed ^ kAuxStream, frame_index);
    const double odometer = (1.0 + scenario.odometer.scale_error) * WheelPath(station) +
                            scenario.odometer.noise_m * aux.Normal();
    Eigen::Vector3d g = pose.rotation.transpose() * Eigen::Vector3d::UnitZ();
    const double sg = scenario.imu.gravity_noise;
    g += sg * Eigen::Vector3d(aux.Normal(), aux.Normal(), aux.Normal());
    meta.index = frame_index;
    meta.stamp_ns = std::llround(truth.time_s * 1e9);
    meta.has_stamp = true;
    meta.odometer_m = odometer;
    meta.gravity = g.normalized();
    truth.odometer_m = odometer;
  }
};

Simulator::Simulator(const Scenario& scenario, const CameraParams& camera, std::uint64_t seed) {
  const std::string problem = CheckScenario(scenario);
  if (!problem.empty()) throw std::invalid_argument("scenario: " + problem);
  if (camera.width < 1 || camera.height < 1 || !(camera.hfov > 0.0 && camera.hfov < 3.1) ||
      !(camera.vfov > 0.0 && camera.vfov < 3.1) || !(camera.max_range_m > camera.min_range_m)) {
    throw std::invalid_argument(
        "camera: need width, height >= 1, fields of view in (0, 178) deg and "
        "max_range_m > min_range_m");
  }
  impl_ = std::make_unique<Impl>(scenario, camera, seed);
  Impl& m = *impl_;
  const double fx = 0.5 * camera.width / std::tan(0.5 * camera.hfov);
  const double fy = 0.5 * camera.height / std::tan(0.5 * camera.vfov);
  const double cx = 0.5 * camera.width;
  const double cy = 0.5 * camera.height;
  m.rays.reserve(static_cast<std::size_t>(camera.width) * camera.height);
  for (int row = 0; row < camera.height; ++row) {
    for (int col = 0; col < camera.width; ++col) {
      // Camera frame: X forward, Y right (columns), Z down (rows).
      m.rays.push_back(
          Eigen::Vector3d(1.0, (col + 0.5 - cx) / fx, (row + 0.5 - cy) / fy).normalized());
    }
  }
  const std::size_t n = m.rays.size();
  m.range.resize(n);
  m.amplitude.resize(n);
  m.concavity.resize(n);
  m.cos_incidence.resize(n);
  m.PrepareOdometer();
}

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

double Simulator::run_length_m() const {
  return impl_->geometry.length();
}

std::uint64_t Simulator::FrameCount(double rate_hz, double from_m, double to_m) const {
  const double from = std::clamp(from_m, 0.0, run_length_m());
  const double to = std::clamp(to_m, 0.0, run_length_m());
  if (to < from || rate_hz <= 0.0) return 0;
  const double step = impl_->scenario.trajectory.speed_m_s / rate_hz;
  return static_cast<std::uint64_t>(std::floor((to - from) / step + 1e-9)) + 1;
}

double Simulator::StationOfFrame(std::uint64_t k, double rate_hz, double from_m) const {
  return from_m + static_cast<double>(k) * impl_->scenario.trajectory.speed_m_s / rate_hz;
}

const Scenario& Simulator::scenario() const {
  return impl_->scenario;
}
const PipelineGeometry& Simulator::geometry() const {
  return impl_->geometry;
}
const CameraParams& Simulator::camera() const {
  return impl_->camera;
}

Eigen::Vector3d Simulator::PixelRay(std::uint32_t row, std::uint32_t col) const {
  return impl_->rays[static_cast<std::size_t>(row) * impl_->camera.width + col];
}

Simulator::WorldPose Simulator::CameraPoseAt(double station_m) const {
  const Impl::Pose p = impl_->PoseAt(station_m);
  return {p.position, p.rotation};
}

void Simulator::Truth(double station_m, std::uint64_t frame_index, FrameTruth& truth) const {
  const Impl::Pose pose = impl_->PoseAt(station_m);
  impl_->FillTruth(station_m, frame_index, pose, truth);
  FrameMeta meta;
  impl_->FillMeta(station_m, frame_index, pose, meta, truth);
}

void Simulator::Render(double station_m, std::uint64_t frame_index, Frame& out,
                       FrameTruth& truth) const {
  const Impl& m = *impl_;
  const PhysicsSpec& ph = m.scenario.physics;
  const CameraParams& cam = m.camera;
  const Impl::Pose pose = m.PoseAt(station_m);
  m.FillTruth(station_m, frame_index, pose, truth);

  const auto width = static_cast<std::uint32_t>(cam.width);
  const auto height = static_cast<std::uint32_t>(cam.height);
  const std::size_t n = m.rays.size();
  if (out.width != width || out.height != height || out.points.size() != n) {
    out.points.resize(n);
  }
  out.width = width;
  out.height = height;
  m.FillMeta(station_m, frame_index, pose, out.meta, truth);

  // Pass 1: exact geometry, the rope, and the noise-free amplitude of every pixel.
  const double t_max = ph.invalid_returns ? 1.1 * cam.max_range_m + 0.5 : 1000.0;
  m.geometry.Prepare(pose.position, pose.rotation, pose.centre.segment, t_max, m.context);
  const double wall_albedo = m.scenario.pipe.reflectivity;
  const Eigen::Vector3d rope_anchor(ph.rope_anchor_x_m, ph.rope_anchor_y_m, ph.rope_anchor_z_m);
  // yaw turns the rope toward +Y, positive pitch lifts it toward −Z (as the camera's own angles).
  const Eigen::Vector3d rope_axis(std::cos(ph.rope_pitch) * std::cos(ph.rope_yaw),
                                  std::cos(ph.rope_pitch) * std::sin(ph.rope_yaw),
                                  -std::sin(ph.rope_pitch));
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& d = m.rays[i];
    const SurfaceHit hit = m.geometry.Trace(m.context, d);
    double t = hit.hit() ? hit.t : kNoHit;
    double cos_inc = hit.cos_incidence;
    double albedo = wall_albedo;
    double conc = hit.concavity;
    if (ph.rope) {
      double t1 = 0.0;
      double t2 = 0.0;
      if (IntersectCircularCylinder(rope_anchor, rope_axis, ph.rope_radius_m,
                                    Eigen::Vector3d::Zero(), d, t1, t2) &&
          t1 > 0.0 && t1 < t) {
        const Eigen::Vector3d p = t1 * d - rope_anchor;
        const double along = p.dot(rope_axis);
        if (along >= 0.0 && along <= ph.rope_length_m) {
          t = t1;
          const Eigen::Vector3d normal = p - along * rope_axis;
          cos_inc = std::abs(d.dot(normal)) / std::max(normal.norm(), 1e-12);
          albedo = ph.rope_reflectivity;
          conc = 0.0;
        }
      }
    }
    if (t == kNoHit) {
      m.range[i] = kNoRange;
      m.amplitude[i] = 0.0f;
      continue;
    }
    m.range[i] = static_cast<float>(t);
    m.amplitude[i] = static_cast<float>(albedo * cos_inc / (t * t));  // cos(incidence)/d²
    m.concavity[i] = static_cast<float>(conc);
    m.cos_incidence[i] = static_cast<float>(cos_inc);
  }

  // Pass 2: flying pixels, multipath, noise, invalid returns. One noise stream per frame,
  // drawn in pixel order: frame k's noise depends only on (seed, k).
  Rng rng(m.seed, frame_index);
  const double cos_max_incidence = std::cos(ph.max_incidence);
  const float edge = static_cast<float>(ph.flying_edge_m);
  for (std::uint32_t row = 0; row < height; ++row) {
    for (std::uint32_t col = 0; col < width; ++col) {
      const std::size_t i = static_cast<std::size_t>(row) * width + col;
      PointXYZI& out_point = out.points[i];
      double r = m.range[i];
      if (!std::isfinite(r)) {
        out_point = {kNaN, kNaN, kNaN, 0.0f};
        continue;
      }
      double amp = m.amplitude[i];
      if (ph.flying_pixels) {
        // Mixed pixel: the footprint straddles a depth edge and returns a blend of both depths.
        std::size_t worst = i;
        float jump = edge;
        const auto consider = [&](std::size_t k) {
          const float rk = m.range[k];
          if (std::isfinite(rk) && std::abs(rk - m.range[i]) > jump) {
            jump = std::abs(rk - m.range[i]);
            worst = k;
          }
        };
        if (col > 0) consider(i - 1);
        if (col + 1 < width) consider(i + 1);
        if (row > 0) consider(i - width);
        if (row + 1 < height) consider(i + width);
        if (worst != i && rng.Uniform() < ph.flying_probability) {
          const double w = rng.Uniform();
          r += w * (m.range[worst] - r);
          amp += w * (m.amplitude[worst] - amp);
        }
      }
      if (ph.invalid_returns) {
        if (m.range[i] > cam.max_range_m || m.range[i] < cam.min_range_m ||
            m.cos_incidence[i] < cos_max_incidence || amp < ph.min_amplitude) {
          out_point = {kNaN, kNaN, kNaN, 0.0f};
          continue;
        }
      }
      if (ph.dropouts && rng.Uniform() < ph.dropout_probability) {
        out_point = {kNaN, kNaN, kNaN, 0.0f};
        continue;
      }
      const double conc = m.concavity[i];
      double sigma_factor = ph.depth_noise_scale;
      if (ph.multipath && conc > 0.0) {
        r += ph.multipath_bias_m * conc;
        sigma_factor *= 1.0 + ph.multipath_noise * conc;
      }
      if (ph.depth_noise) {
        // σ ∝ 1/amplitude (1/SNR), with a floor and a cap (docs/glossary.md, ToF error physics).
        const double sigma = std::clamp(ph.depth_sigma_unit_m / std::max(amp, 1e-12),
                                        ph.depth_sigma_floor_m, ph.depth_sigma_max_m);
        r += sigma_factor * sigma * rng.Normal();
      }
      if (ph.invalid_returns && (r > cam.max_range_m || r < cam.min_range_m)) {
        out_point = {kNaN, kNaN, kNaN, 0.0f};
        continue;
      }
      double intensity = ph.intensity_gain * amp;
      if (ph.intensity_noise) intensity *= 1.0 + ph.intensity_noise_rel * rng.Normal();
      intensity = std::clamp(intensity, 0.0, ph.intensity_saturation);
      const Eigen::Vector3d& d = m.rays[i];
      out_point = {static_cast<float>(r * d.x()), static_cast<float>(r * d.y()),
                   static_cast<float>(r * d.z()), static_cast<float>(intensity)};
    }
  }
}

}  // namespace etde::sim
