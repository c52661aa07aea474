#include "etde/sim/simulator.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "etde/sim/pipeline_geometry.h"
#include "etde/sim/rng.h"
#include "etde/sim/scenario.h"
#include "etde/tof_multipath.h"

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

double WrapAngle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

// A uniform number in [0, 1) from (index, salt) alone: surface features must not depend on the
// noise seed (every frame and seed sees the same pipe).
double HashUniform(std::uint64_t index, std::uint64_t salt) {
  std::uint64_t state = index * 0x9E3779B97F4A7C15ull ^ salt;
  return static_cast<double>(SplitMix64(state) >> 11) * 0x1.0p-53;
}

// What the wall is like at a hit: albedo, the weld bead's displacement and the wet patches'
// specular lobe, all from the hit's station and angle.
struct WallLook {
  double albedo = 0.0;
  double specular = 0.0;      // extra amplitude × range² (wet patches)
  double displacement = 0.0;  // bead height at the hit (inward, metres)
  double slope = 0.0;         // d(bead height) / d(station)
};

// A pixel's phasor at each modulation frequency (one_bounce).
struct PixelPhasor {
  std::complex<double> f1;
  std::complex<double> f2;
};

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
  // Surface effects and one_bounce multipath.
  std::vector<double> weld_stations;  // sorted
  double fx = 1.0, fy = 1.0;          // pinhole focal lengths, pixels
  mutable std::vector<float> albedo;  // per pixel, 0 where the pixel is not on the wall
  mutable std::vector<WallPatch> patches;
  mutable std::vector<PixelPhasor> receivers;  // indirect sums at the receiver nodes
  mutable std::vector<float> receiver_range;   // the node's range (inf: no wall)
  mutable std::vector<PixelPhasor> phasor;     // per pixel
  std::vector<int> node_rows, node_cols;       // receiver nodes' pixel coordinates

  Impl(const Scenario& s, const CameraParams& c, std::uint64_t sd)
      : scenario(s), camera(c), seed(sd), geometry(s) {}

  void PrepareWelds() {
    // A girth weld at every joint between pieces and every spacing along each straight.
    for (const PlacedSegment& seg : geometry.segments()) {
      if (seg.index > 0) weld_stations.push_back(seg.start_station);
      if (seg.spec.kind != SegmentKind::kStraight) continue;
      for (double u = scenario.physics.weld_spacing_m; u < seg.length - 1e-6;
           u += scenario.physics.weld_spacing_m) {
        weld_stations.push_back(seg.start_station + u);
      }
    }
    std::sort(weld_stations.begin(), weld_stations.end());
  }

  // One-bounce multipath (etde/tof_multipath.h) for the frame whose pass 1 filled range,
  // amplitude and albedo: the lit wall as patches of patch_px² pixels, the indirect sum exact
  // at receiver nodes every receiver_px pixels and interpolated between nodes on the same
  // surface (exact at pixels without such nodes), then every pixel's phasor at both frequencies.
  void OneBounce() const {
    const PhysicsSpec& ph = scenario.physics;
    const int width = camera.width;
    const int height = camera.height;
    const std::array<double, 2> kappa{
        2.0 * std::numbers::pi * ph.multipath_frequency_1_hz / kSpeedOfLight,
        2.0 * std::numbers::pi * ph.multipath_frequency_2_hz / kSpeedOfLight};
    // Patches: blocks of patch_px² pixels, split in four (down to 1 pixel) while the ranges in
    // a block spread by more than kPatchDepthSpan of the nearest, so that a grazing far wall (a
    // long strip per block) is sampled finely; each leaf is the wall hit through its centre with
    // the solid angle of its pixels that see the wall (a pixel subtends cos³γ / (f_x f_y)).
    patches.clear();
    const int step = ph.multipath_patch_px;
    for (int r0 = 0; r0 < height; r0 += step) {
      for (int c0 = 0; c0 < width; c0 += step) AddPatches(r0, c0, step, step);
    }
    // Receiver nodes: the exact indirect sum without the receiver's own albedo and path t_X.
    std::array<std::complex<double>, 2> sum{};
    for (std::size_t jr = 0; jr < node_rows.size(); ++jr) {
      for (std::size_t jc = 0; jc < node_cols.size(); ++jc) {
        const std::size_t node = jr * node_cols.size() + jc;
        const std::size_t i = static_cast<std::size_t>(node_rows[jr]) * width + node_cols[jc];
        receiver_range[node] = kNoRange;
        if (!(albedo[i] > 0.0f)) continue;
        const SurfaceHit hit = geometry.Trace(context, rays[i]);
        if (!hit.hit()) continue;
        IndirectSum(patches, hit.t * rays[i], hit.normal, kappa, sum);
        // Stored relative to the node's own path t_X (the phase that varies fastest across the
        // image), so that interpolating between nodes of different range does not cancel.
        receivers[node] = {sum[0] * std::polar(1.0, -kappa[0] * hit.t),
                           sum[1] * std::polar(1.0, -kappa[1] * hit.t)};
        receiver_range[node] = static_cast<float>(hit.t);
      }
    }
    // Every pixel: direct a e^{iκ2t} plus ρ_X · S · e^{iκt}, S bilinear over the cell's nodes
    // whose range agrees with the pixel's (same surface), else summed exactly.
    std::size_t jr = 0;
    for (int row = 0; row < height; ++row) {
      while (jr + 2 < node_rows.size() && row >= node_rows[jr + 1]) ++jr;
      const double v = node_rows.size() < 2
                           ? 0.0
                           : std::clamp(double(row - node_rows[jr]) /
                                            std::max(1, node_rows[jr + 1] - node_rows[jr]),
                                        0.0, 1.0);
      std::size_t jc = 0;
      for (int col = 0; col < width; ++col) {
        while (jc + 2 < node_cols.size() && col >= node_cols[jc + 1]) ++jc;
        const std::size_t i = static_cast<std::size_t>(row) * width + col;
        const double t = range[i];
        if (!std::isfinite(t)) {
          phasor[i] = {};
          continue;
        }
        const double a = amplitude[i];
        PixelPhasor p{std::polar(a, 2.0 * kappa[0] * t), std::polar(a, 2.0 * kappa[1] * t)};
        if (albedo[i] > 0.0f) {
          const double u = node_cols.size() < 2
                               ? 0.0
                               : std::clamp(double(col - node_cols[jc]) /
                                                std::max(1, node_cols[jc + 1] - node_cols[jc]),
                                            0.0, 1.0);
          std::complex<double> s1;
          std::complex<double> s2;
          double weight = 0.0;
          const double tolerance = kSameSurface * t;
          const auto take = [&](std::size_t r, std::size_t c, double w) {
            const std::size_t node = r * node_cols.size() + c;
            if (w <= 0.0 || !(std::abs(receiver_range[node] - t) < tolerance)) return;
            s1 += w * receivers[node].f1;
            s2 += w * receivers[node].f2;
            weight += w;
          };
          const std::size_t r1 = std::min(jr + 1, node_rows.size() - 1);
          const std::size_t c1 = std::min(jc + 1, node_cols.size() - 1);
          take(jr, jc, (1.0 - u) * (1.0 - v));
          take(jr, c1, u * (1.0 - v));
          take(r1, jc, (1.0 - u) * v);
          take(r1, c1, u * v);
          if (weight > 0.25) {
            s1 /= weight;
            s2 /= weight;
          } else {
            const SurfaceHit hit = geometry.Trace(context, rays[i]);
            IndirectSum(patches, hit.t * rays[i], hit.normal, kappa, sum);
            s1 = sum[0] * std::polar(1.0, -kappa[0] * t);
            s2 = sum[1] * std::polar(1.0, -kappa[1] * t);
          }
          p.f1 += static_cast<double>(albedo[i]) * s1 * std::polar(1.0, 2.0 * kappa[0] * t);
          p.f2 += static_cast<double>(albedo[i]) * s2 * std::polar(1.0, 2.0 * kappa[1] * t);
        }
        phasor[i] = p;
      }
    }
  }

  // A block is split while its ranges spread by more than this fraction of its nearest (+5 cm);
  // nodes within this fraction of a pixel's range are taken to lie on its surface.
  static constexpr double kPatchDepthSpan = 0.15;
  static constexpr double kSameSurface = 0.15;

  void AddPatches(int r0, int c0, int rows, int cols) const {
    const int r1 = std::min(camera.height, r0 + rows);
    const int c1 = std::min(camera.width, c0 + cols);
    if (r1 <= r0 || c1 <= c0) return;
    double omega = 0.0;
    float near = kNoRange;
    float far = 0.0f;
    for (int r = r0; r < r1; ++r) {
      for (int c = c0; c < c1; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * camera.width + c;
        if (!(albedo[i] > 0.0f)) continue;
        omega += std::pow(rays[i].x(), 3) / (fx * fy);
        near = std::min(near, range[i]);
        far = std::max(far, range[i]);
      }
    }
    if (omega <= 0.0) return;
    if (far - near > kPatchDepthSpan * near + 0.05 && (r1 - r0 > 1 || c1 - c0 > 1)) {
      const int half_rows = (r1 - r0 + 1) / 2;
      const int half_cols = (c1 - c0 + 1) / 2;
      AddPatches(r0, c0, half_rows, half_cols);
      AddPatches(r0, c0 + half_cols, half_rows, c1 - c0 - half_cols);
      AddPatches(r0 + half_rows, c0, r1 - r0 - half_rows, half_cols);
      AddPatches(r0 + half_rows, c0 + half_cols, r1 - r0 - half_rows, c1 - c0 - half_cols);
      return;
    }
    const Eigen::Vector3d d = Eigen::Vector3d(1.0, (0.5 * (c0 + c1) - 0.5 * camera.width) / fx,
                                              (0.5 * (r0 + r1) - 0.5 * camera.height) / fy)
                                  .normalized();
    const SurfaceHit hit = geometry.Trace(context, d);
    if (!hit.hit()) return;
    patches.push_back({hit.t * d, hit.normal, Look(hit).albedo, omega});
  }

  WallLook Look(const SurfaceHit& hit) const {
    const PhysicsSpec& ph = scenario.physics;
    WallLook look;
    look.albedo = scenario.pipe.reflectivity;
    const double s = hit.station;
    if (ph.welds && !weld_stations.empty()) {
      const auto it = std::lower_bound(weld_stations.begin(), weld_stations.end(), s);
      double u = std::numeric_limits<double>::infinity();
      if (it != weld_stations.end()) u = s - *it;
      if (it != weld_stations.begin() && std::abs(s - *(it - 1)) < std::abs(u)) u = s - *(it - 1);
      const double w = ph.weld_width_m;
      if (std::abs(u) < 0.5 * w) {
        // Raised-cosine bead h cos²(π u / w): smooth, zero slope at its feet.
        const double c = std::cos(std::numbers::pi * u / w);
        look.displacement = ph.weld_height_m * c * c;
        look.slope =
            -ph.weld_height_m * std::numbers::pi / w * std::sin(2.0 * std::numbers::pi * u / w);
        look.albedo *= ph.weld_albedo_factor;
      }
    }
    if (ph.reflectivity_patches && hit.surface != SurfaceKind::kTeeBranchWall &&
        hit.surface != SurfaceKind::kTeeCap) {
      const double spacing = ph.patch_spacing_m;
      const auto k = static_cast<std::uint64_t>(std::max(0.0, std::floor(s / spacing)));
      const double start = k * spacing + HashUniform(k, 1) * (spacing - ph.patch_length_m);
      const double centre = 2.0 * std::numbers::pi * HashUniform(k, 2);
      if (s >= start && s <= start + ph.patch_length_m &&
          std::abs(WrapAngle(hit.around - centre)) <= 0.5 * ph.patch_arc) {
        switch (k % 3) {
          case 0:
            look.albedo *= ph.patch_dark_factor;
            break;
          case 1:
            look.albedo *= ph.patch_bright_factor;
            break;
          default: {
            // Co-located source and camera: the mirror direction is 2 × incidence off the ray.
            look.albedo *= ph.patch_wet_factor;
            const double c2 = 2.0 * hit.cos_incidence * hit.cos_incidence - 1.0;
            if (c2 > 0.0)
              look.specular = ph.patch_specular_gain * std::pow(c2, ph.patch_specular_exponent);
            break;
          }
        }
      }
    }
    return look;
  }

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
  m.albedo.resize(n);
  m.fx = fx;
  m.fy = fy;
  m.PrepareOdometer();
  m.PrepareWelds();
  if (scenario.physics.multipath &&
      scenario.physics.multipath_model == MultipathModel::kOneBounce) {
    const int step = scenario.physics.multipath_receiver_px;
    for (int r = 0;; r += step) {
      m.node_rows.push_back(std::min(r, camera.height - 1));
      if (r >= camera.height - 1) break;
    }
    for (int c = 0;; c += step) {
      m.node_cols.push_back(std::min(c, camera.width - 1));
      if (c >= camera.width - 1) break;
    }
    m.receivers.resize(m.node_rows.size() * m.node_cols.size());
    m.receiver_range.resize(m.receivers.size());
    m.phasor.resize(n);
  }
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
  const bool surface_effects = ph.welds || ph.reflectivity_patches;
  const bool one_bounce = ph.multipath && ph.multipath_model == MultipathModel::kOneBounce;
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
    double specular = 0.0;
    if (surface_effects && hit.hit()) {
      const WallLook look = m.Look(hit);
      albedo = look.albedo;
      specular = look.specular;
      if (look.displacement > 0.0) {
        // The bead moves the wall toward the lens along its normal and tilts it by its slope
        // (first order; the slope bound keeps grazing rays from running far up the bead).
        const double bound = 2.0 * ph.weld_height_m / ph.weld_width_m;
        t -= look.displacement / std::max(cos_inc, bound);
        const Eigen::Vector3d n_bead = (hit.normal - look.slope * hit.axial).normalized();
        cos_inc = std::min(1.0, std::abs(d.dot(n_bead)));
      }
    }
    double on_wall = albedo;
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
          specular = 0.0;
          on_wall = 0.0;
        }
      }
    }
    if (t == kNoHit) {
      m.range[i] = kNoRange;
      m.amplitude[i] = 0.0f;
      m.albedo[i] = 0.0f;
      continue;
    }
    m.range[i] = static_cast<float>(t);
    m.amplitude[i] = static_cast<float>((albedo * cos_inc + specular) / (t * t));  // cos/d²
    m.albedo[i] = static_cast<float>(on_wall);
    m.concavity[i] = static_cast<float>(conc);
    m.cos_incidence[i] = static_cast<float>(cos_inc);
  }

  if (one_bounce) m.OneBounce();
  const std::array<double, 2> frequencies{ph.multipath_frequency_1_hz, ph.multipath_frequency_2_hz};
  // Equal phase noise σ_φ at both frequencies gives the fused range σ = c σ_φ / (4π √Σf²):
  // σ_φ is set so that σ matches the depth-noise model of the amplitude.
  const double phase_per_sigma =
      4.0 * std::numbers::pi * std::hypot(frequencies[0], frequencies[1]) / kSpeedOfLight;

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
      PixelPhasor mixed = one_bounce ? m.phasor[i] : PixelPhasor{};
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
          if (one_bounce) {
            // The footprint's two returns add as phasors (the range blend above is not used).
            const PixelPhasor& q = m.phasor[worst];
            mixed.f1 += w * (q.f1 - mixed.f1);
            mixed.f2 += w * (q.f2 - mixed.f2);
          }
        }
      }
      if (one_bounce) amp = std::abs(mixed.f1);
      if (ph.invalid_returns) {
        if (m.range[i] > cam.max_range_m || m.range[i] < cam.min_range_m ||
            m.cos_incidence[i] < cos_max_incidence || amp < ph.min_amplitude) {
          out_point = {kNaN, kNaN, kNaN, 0.0f};
          continue;
        }
      }
      if (ph.saturation && amp > ph.saturation_amplitude) {
        out_point = {kNaN, kNaN, kNaN, 0.0f};
        continue;
      }
      if (ph.dropouts && rng.Uniform() < ph.dropout_probability) {
        out_point = {kNaN, kNaN, kNaN, 0.0f};
        continue;
      }
      const double conc = m.concavity[i];
      double sigma_factor = ph.depth_noise_scale;
      if (one_bounce) {
        // Each frequency's wrapped phase, with phase noise from its own amplitude, unwrapped.
        const std::array<std::complex<double>, 2> z{mixed.f1, mixed.f2};
        std::array<double, 2> phase{};
        for (std::size_t k = 0; k < 2; ++k) {
          double phi = std::arg(z[k]);
          if (ph.depth_noise) {
            const double sigma = std::clamp(ph.depth_sigma_unit_m / std::max(std::abs(z[k]), 1e-12),
                                            ph.depth_sigma_floor_m, ph.depth_sigma_max_m);
            phi += sigma_factor * sigma * phase_per_sigma * rng.Normal();
          }
          phase[k] = phi - 2.0 * std::numbers::pi * std::floor(phi / (2.0 * std::numbers::pi));
        }
        r = UnwrapRange(frequencies, phase, cam.max_range_m);
      } else if (ph.multipath && conc > 0.0) {
        r += ph.multipath_bias_m * conc;
        sigma_factor *= 1.0 + ph.multipath_noise * conc;
      }
      if (ph.depth_noise && !one_bounce) {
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
