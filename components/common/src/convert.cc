#include "etde/dds/convert.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace etde::dds {
namespace {

bool Finite(double v) {
  return std::isfinite(v);
}

// Core enum <-> wire enum (idl/etde_msgs.idl), one explicit mapping per direction. Each switch
// names every enumerator and has no default, so -Wswitch (-Wall -Werror) fails the build when
// either side gains a value the other lacks. Cyclone's deserializer rejects a wire value outside
// the IDL enum, so the value after a FromWire switch is unreachable for a received sample; it
// is the state that trusts nothing.
etde_msg_PoseStatus ToWire(PoseStatus s) {
  switch (s) {
    case PoseStatus::kOk:
      return etde_msg_POSE_OK;
    case PoseStatus::kTooFewPoints:
      return etde_msg_POSE_TOO_FEW_POINTS;
    case PoseStatus::kNoConvergence:
      return etde_msg_POSE_NO_CONVERGENCE;
    case PoseStatus::kImplausibleDiameter:
      return etde_msg_POSE_IMPLAUSIBLE_DIAMETER;
    case PoseStatus::kTooManyOutliers:
      return etde_msg_POSE_TOO_MANY_OUTLIERS;
    case PoseStatus::kNoGravity:
      return etde_msg_POSE_NO_GRAVITY;
  }
  return etde_msg_POSE_TOO_FEW_POINTS;
}

PoseStatus FromWire(etde_msg_PoseStatus s) {
  switch (s) {
    case etde_msg_POSE_OK:
      return PoseStatus::kOk;
    case etde_msg_POSE_TOO_FEW_POINTS:
      return PoseStatus::kTooFewPoints;
    case etde_msg_POSE_NO_CONVERGENCE:
      return PoseStatus::kNoConvergence;
    case etde_msg_POSE_IMPLAUSIBLE_DIAMETER:
      return PoseStatus::kImplausibleDiameter;
    case etde_msg_POSE_TOO_MANY_OUTLIERS:
      return PoseStatus::kTooManyOutliers;
    case etde_msg_POSE_NO_GRAVITY:
      return PoseStatus::kNoGravity;
  }
  return PoseStatus::kTooFewPoints;
}

// The numbers agree too (the offline JSON and the logs print the core value's name, the wire
// carries the IDL's): a reordered enum on either side fails here.
static_assert(etde_msg_POSE_OK == static_cast<int>(PoseStatus::kOk));
static_assert(etde_msg_POSE_TOO_FEW_POINTS == static_cast<int>(PoseStatus::kTooFewPoints));
static_assert(etde_msg_POSE_NO_CONVERGENCE == static_cast<int>(PoseStatus::kNoConvergence));
static_assert(etde_msg_POSE_IMPLAUSIBLE_DIAMETER ==
              static_cast<int>(PoseStatus::kImplausibleDiameter));
static_assert(etde_msg_POSE_TOO_MANY_OUTLIERS == static_cast<int>(PoseStatus::kTooManyOutliers));
static_assert(etde_msg_POSE_NO_GRAVITY == static_cast<int>(PoseStatus::kNoGravity));

etde_msg_PipeType ToWire(PipeType t) {
  switch (t) {
    case PipeType::kStraight:
      return etde_msg_PIPE_STRAIGHT;
    case PipeType::kElbow:
      return etde_msg_PIPE_ELBOW;
    case PipeType::kTee:
      return etde_msg_PIPE_TEE;
  }
  return etde_msg_PIPE_STRAIGHT;
}

PipeType FromWire(etde_msg_PipeType t) {
  switch (t) {
    case etde_msg_PIPE_STRAIGHT:
      return PipeType::kStraight;
    case etde_msg_PIPE_ELBOW:
      return PipeType::kElbow;
    case etde_msg_PIPE_TEE:
      return PipeType::kTee;
  }
  return PipeType::kStraight;
}

etde_msg_BendState ToWire(BendState s) {
  switch (s) {
    case BendState::kNone:
      return etde_msg_BEND_NONE;
    case BendState::kApproaching:
      return etde_msg_BEND_APPROACHING;
    case BendState::kInside:
      return etde_msg_BEND_INSIDE;
    case BendState::kLeaving:
      return etde_msg_BEND_LEAVING;
  }
  return etde_msg_BEND_NONE;
}

BendState FromWire(etde_msg_BendState s) {
  switch (s) {
    case etde_msg_BEND_NONE:
      return BendState::kNone;
    case etde_msg_BEND_APPROACHING:
      return BendState::kApproaching;
    case etde_msg_BEND_INSIDE:
      return BendState::kInside;
    case etde_msg_BEND_LEAVING:
      return BendState::kLeaving;
  }
  return BendState::kNone;
}

etde_msg_TrackKind ToWire(TrackKind k) {
  switch (k) {
    case TrackKind::kElbow:
      return etde_msg_TRACK_ELBOW;
    case TrackKind::kTee:
      return etde_msg_TRACK_TEE;
  }
  return etde_msg_TRACK_ELBOW;
}

TrackKind FromWire(etde_msg_TrackKind k) {
  switch (k) {
    case etde_msg_TRACK_ELBOW:
      return TrackKind::kElbow;
    case etde_msg_TRACK_TEE:
      return TrackKind::kTee;
  }
  return TrackKind::kElbow;
}

etde_msg_TrackStatus ToWire(TrackStatus s) {
  switch (s) {
    case TrackStatus::kTentative:
      return etde_msg_TRACK_TENTATIVE;
    case TrackStatus::kConfirmed:
      return etde_msg_TRACK_CONFIRMED;
    case TrackStatus::kClosed:
      return etde_msg_TRACK_CLOSED;
  }
  return etde_msg_TRACK_TENTATIVE;
}

TrackStatus FromWire(etde_msg_TrackStatus s) {
  switch (s) {
    case etde_msg_TRACK_TENTATIVE:
      return TrackStatus::kTentative;
    case etde_msg_TRACK_CONFIRMED:
      return TrackStatus::kConfirmed;
    case etde_msg_TRACK_CLOSED:
      return TrackStatus::kClosed;
  }
  return TrackStatus::kTentative;
}

template <typename Msg, typename Estimate>
void EstimateToWire(const Estimate& e, Msg& msg) {
  msg.frame_index = e.frame_index;
  msg.detected = e.detected;
  msg.coverage.inner_occupied = e.coverage.inner_occupied;
  msg.coverage.outer_occupied = e.coverage.outer_occupied;
  msg.theta_known = e.theta.has_value();
  msg.theta = e.theta.value_or(0.0);
  msg.radius_known = e.radius.has_value();
  msg.radius = e.radius.value_or(0.0);
  msg.distance_known = e.distance.has_value();
  msg.distance = e.distance.value_or(0.0);
  msg.length_known = e.length.has_value();
  msg.length = e.length.value_or(0.0);
}

template <typename Estimate, typename Msg>
Estimate EstimateFromWire(const Msg& msg) {
  Estimate e;
  e.frame_index = msg.frame_index;
  e.detected = msg.detected;
  e.coverage.inner_occupied = msg.coverage.inner_occupied;
  e.coverage.outer_occupied = msg.coverage.outer_occupied;
  if (msg.theta_known) e.theta = msg.theta;
  if (msg.radius_known) e.radius = msg.radius;
  if (msg.distance_known) e.distance = msg.distance;
  if (msg.length_known) e.length = msg.length;
  return e;
}

}  // namespace

std::string_view ToString(SampleCheck check) {
  switch (check) {
    case SampleCheck::kOk:
      return "ok";
    case SampleCheck::kEmpty:
      return "empty";
    case SampleCheck::kCountMismatch:
      return "point count differs from width x height";
    case SampleCheck::kTooLarge:
      return "absurd size";
    case SampleCheck::kBadMetadata:
      return "non-finite or invalid metadata";
  }
  return "unknown";
}

FrameSampleView ViewOf(const etde_msg_PointCloudFrame& msg) {
  return {msg.frame_index, msg.stamp_ns, msg.has_stamp, msg.publish_ns,   msg.odometer_m,
          msg.gravity,     msg.width,    msg.height,    msg.xyzi._buffer, msg.xyzi._length};
}

FrameSampleView ViewOf(const etde_msg_PointCloudFrameShm& msg) {
  constexpr std::uint64_t kFloats = sizeof msg.xyzi / sizeof msg.xyzi[0];
  static_assert(kFloats == 4ull * etde_msg_SHM_FRAME_MAX_POINTS, "xyzi holds 4 floats per point");
  const std::uint64_t floats = 4ull * msg.width * msg.height;
  return {msg.frame_index,
          msg.stamp_ns,
          msg.has_stamp,
          msg.publish_ns,
          msg.odometer_m,
          msg.gravity,
          msg.width,
          msg.height,
          msg.xyzi,
          msg.width <= etde_msg_SHM_FRAME_MAX_POINTS && floats <= kFloats ? floats : kFloats};
}

SampleCheck CheckFrame(const FrameSampleView& msg) {
  const std::uint64_t n = static_cast<std::uint64_t>(msg.width) * msg.height;
  if (msg.width > kMaxFramePoints || msg.height > kMaxFramePoints || n > kMaxFramePoints) {
    return SampleCheck::kTooLarge;
  }
  if (n == 0 && msg.xyzi_length == 0) return SampleCheck::kEmpty;
  if (msg.xyzi_length != 4 * n) return SampleCheck::kCountMismatch;
  const double g = std::sqrt(msg.gravity.x * msg.gravity.x + msg.gravity.y * msg.gravity.y +
                             msg.gravity.z * msg.gravity.z);
  if (!Finite(msg.odometer_m) || !Finite(g) || g < 0.5 || g > 1.5 ||
      (msg.has_stamp && msg.stamp_ns < 0)) {
    return SampleCheck::kBadMetadata;
  }
  return SampleCheck::kOk;
}

namespace {

// The header fields of either frame type (PointCloudFrame, PointCloudFrameShm).
template <typename FrameMsg>
void FrameHeaderToWire(const Frame& frame, std::string_view sensor_id, std::int64_t publish_ns,
                       FrameMsg& msg) {
  std::snprintf(msg.sensor_id, sizeof msg.sensor_id, "%.*s", static_cast<int>(sensor_id.size()),
                sensor_id.data());
  msg.frame_index = frame.meta.index;
  msg.stamp_ns = frame.meta.stamp_ns;
  msg.has_stamp = frame.meta.has_stamp;
  msg.publish_ns = publish_ns;
  msg.odometer_m = frame.meta.odometer_m;
  msg.gravity = {frame.meta.gravity.x(), frame.meta.gravity.y(), frame.meta.gravity.z()};
  msg.width = frame.width;
  msg.height = frame.height;
}

}  // namespace

void FrameToWire(const Frame& frame, std::string_view sensor_id, std::int64_t publish_ns,
                 etde_msg_PointCloudFrame& msg) {
  FrameHeaderToWire(frame, sensor_id, publish_ns, msg);
  // PointXYZI is four packed float32 (static_assert in frame.h): borrow it as float[4n].
  msg.xyzi._buffer = const_cast<float*>(reinterpret_cast<const float*>(frame.points.data()));
  msg.xyzi._length = static_cast<std::uint32_t>(4 * frame.points.size());
  msg.xyzi._maximum = msg.xyzi._length;
  msg.xyzi._release = false;
}

bool FitsShmFrame(const Frame& frame) {
  return frame.points.size() <= etde_msg_SHM_FRAME_MAX_POINTS;
}

void FrameToShmWire(const Frame& frame, std::string_view sensor_id, std::int64_t publish_ns,
                    etde_msg_PointCloudFrameShm& msg) {
  FrameHeaderToWire(frame, sensor_id, publish_ns, msg);
  std::memcpy(msg.xyzi, frame.points.data(), frame.points.size() * sizeof(PointXYZI));
}

void WireToFrame(const FrameSampleView& msg, Frame& frame) {
  frame.width = msg.width;
  frame.height = msg.height;
  const std::size_t n = msg.xyzi_length / 4;
  if (frame.points.size() != n) frame.points.resize(n);
  // PointXYZI is four packed float32 with default member initializers only (frame.h).
  std::memcpy(static_cast<void*>(frame.points.data()), msg.xyzi, n * sizeof(PointXYZI));
  frame.meta.index = msg.frame_index;
  frame.meta.stamp_ns = msg.stamp_ns;
  frame.meta.has_stamp = msg.has_stamp;
  frame.meta.odometer_m = msg.odometer_m;
  frame.meta.gravity = {msg.gravity.x, msg.gravity.y, msg.gravity.z};
}

void PoseToWire(const PoseResult& pose, etde_msg_PoseResult& msg) {
  msg.status = ToWire(pose.status);
  const PipePose& p = pose.pose;
  msg.pose = {p.d_max, p.d_min, p.roll, p.pitch, p.yaw, p.dy, p.dz, p.ovality_angle};
  msg.num_sampled = pose.num_sampled;
  msg.num_inliers = pose.num_inliers;
  msg.iterations = pose.iterations;
  msg.rms_residual_m = pose.rms_residual_m;
}

PoseResult PoseFromWire(const etde_msg_PoseResult& msg) {
  PoseResult r;
  r.status = FromWire(msg.status);
  const etde_msg_PipePose& p = msg.pose;
  r.pose.d_max = p.d_max;
  r.pose.d_min = p.d_min;
  r.pose.roll = p.roll;
  r.pose.pitch = p.pitch;
  r.pose.yaw = p.yaw;
  r.pose.dy = p.dy;
  r.pose.dz = p.dz;
  r.pose.ovality_angle = p.ovality_angle;
  r.num_sampled = msg.num_sampled;
  r.num_inliers = msg.num_inliers;
  r.iterations = msg.iterations;
  r.rms_residual_m = msg.rms_residual_m;
  return r;
}

SampleCheck CheckWorkItem(const etde_msg_WorkItemHeader& h, const dds_sequence_float& xyzi) {
  if (xyzi._length % 4 != 0) return SampleCheck::kCountMismatch;
  if (xyzi._length / 4 > kMaxWorkItemPoints) return SampleCheck::kTooLarge;
  if (!Finite(h.odometer_m) || !Finite(h.pipe.d_max) || !Finite(h.pipe.d_min) ||
      !Finite(h.pipe.ovality_angle) || (h.pose_ok && (h.pipe.d_max <= 0 || h.pipe.d_min <= 0))) {
    return SampleCheck::kBadMetadata;
  }
  return SampleCheck::kOk;
}

void WorkItemToWire(const WorkItemHeader& header, const ScsCloud& points, std::int64_t publish_ns,
                    etde_msg_WorkItemHeader& mh, dds_sequence_float& xyzi) {
  mh.frame_index = header.frame_index;
  mh.stamp_ns = header.stamp_ns;
  mh.publish_ns = publish_ns;
  mh.odometer_m = header.odometer_m;
  mh.pose_ok = header.pose_ok;
  mh.pipe = {header.pipe.d_max, header.pipe.d_min, header.pipe.ovality_angle};
  mh.dropped = static_cast<std::uint32_t>(points.dropped());
  static_assert(sizeof(ScsPoint) == 4 * sizeof(float));
  xyzi._buffer = const_cast<float*>(reinterpret_cast<const float*>(points.data()));
  xyzi._length = static_cast<std::uint32_t>(4 * points.size());
  xyzi._maximum = xyzi._length;
  xyzi._release = false;
}

void WorkItemFromWire(const etde_msg_WorkItemHeader& mh, const dds_sequence_float& xyzi,
                      WorkItemHeader& header, ScsCloud& points) {
  header.frame_index = mh.frame_index;
  header.stamp_ns = mh.stamp_ns;
  header.odometer_m = mh.odometer_m;
  header.pose_ok = mh.pose_ok;
  header.pipe = {mh.pipe.d_max, mh.pipe.d_min, mh.pipe.ovality_angle};
  const std::size_t n = xyzi._length / 4;
  points.Clear();
  if (points.capacity() < n) points.Reserve(n);
  const float* f = xyzi._buffer;
  for (std::size_t i = 0; i < n; ++i, f += 4) points.Push({f[0], f[1], f[2], f[3]});
}

void ElbowToWire(const ElbowEstimate& e, etde_msg_ElbowEstimate& msg) {
  EstimateToWire(e, msg);
}
ElbowEstimate ElbowFromWire(const etde_msg_ElbowEstimate& msg) {
  return EstimateFromWire<ElbowEstimate>(msg);
}
void TeeToWire(const TeeEstimate& e, etde_msg_TeeEstimate& msg) {
  EstimateToWire(e, msg);
}
TeeEstimate TeeFromWire(const etde_msg_TeeEstimate& msg) {
  return EstimateFromWire<TeeEstimate>(msg);
}

void BendToWire(const BendReport& b, etde_msg_BendReport& msg) {
  auto put = [](const std::optional<double>& v, bool& known, double& value) {
    known = v.has_value();
    value = v.value_or(0.0);
  };
  msg.state = ToWire(b.state);
  put(b.start_distance_m, msg.start_distance_known, msg.start_distance);
  put(b.arc_m, msg.arc_known, msg.arc);
  put(b.remaining_m, msg.remaining_known, msg.remaining);
  put(b.theta, msg.theta_known, msg.theta);
  put(b.radius, msg.radius_known, msg.radius);
  put(b.length, msg.length_known, msg.length);
}

BendReport BendFromWire(const etde_msg_BendReport& msg) {
  auto get = [](bool known, double value) {
    return known ? std::optional<double>(value) : std::nullopt;
  };
  BendReport b;
  b.state = FromWire(msg.state);
  b.start_distance_m = get(msg.start_distance_known, msg.start_distance);
  b.arc_m = get(msg.arc_known, msg.arc);
  b.remaining_m = get(msg.remaining_known, msg.remaining);
  b.theta = get(msg.theta_known, msg.theta);
  b.radius = get(msg.radius_known, msg.radius);
  b.length = get(msg.length_known, msg.length);
  return b;
}

void ReportToWire(const FrameReport& r, etde_msg_FrameReport& msg) {
  msg.frame_index = r.frame_index;
  msg.stamp_ns = r.stamp_ns;
  msg.odometer_m = r.odometer_m;
  msg.pipe_type = ToWire(r.pipe_type);
  PoseToWire(r.pose, msg.pose);
  msg.pose_held = r.pose_held;
  msg.elbow_present = r.elbow.has_value();
  msg.elbow = {};
  if (r.elbow) ElbowToWire(*r.elbow, msg.elbow);
  msg.tee_present = r.tee.has_value();
  msg.tee = {};
  if (r.tee) TeeToWire(*r.tee, msg.tee);
  msg.degraded = r.degraded;
  BendToWire(r.bend, msg.bend);
}

FrameReport ReportFromWire(const etde_msg_FrameReport& msg) {
  FrameReport r;
  r.frame_index = msg.frame_index;
  r.stamp_ns = msg.stamp_ns;
  r.odometer_m = msg.odometer_m;
  r.pipe_type = FromWire(msg.pipe_type);
  r.pose = PoseFromWire(msg.pose);
  r.pose_held = msg.pose_held;
  if (msg.elbow_present) r.elbow = ElbowFromWire(msg.elbow);
  if (msg.tee_present) r.tee = TeeFromWire(msg.tee);
  r.degraded = msg.degraded;
  r.bend = BendFromWire(msg.bend);
  return r;
}

namespace {

etde_msg_TrackedValue ValueToWire(const TrackedValue& v) {
  etde_msg_TrackedValue w{};
  w.known = v.known;
  w.estimate = v.known ? v.value : 0.0;
  w.sigma = v.known ? v.sigma : 0.0;
  w.fused = v.fused;
  w.rejected = v.rejected;
  return w;
}

TrackedValue ValueFromWire(const etde_msg_TrackedValue& w) {
  TrackedValue v;
  v.known = w.known;
  if (w.known) {
    v.value = w.estimate;
    v.sigma = w.sigma;
  }
  v.fused = w.fused;
  v.rejected = w.rejected;
  return v;
}

}  // namespace

void TracksToWire(const FeatureTracks& tracks, WireTrackStorage& storage,
                  etde_msg_FeatureTracks& msg) {
  msg.frame_index = tracks.frame_index;
  msg.odometer_m = tracks.odometer_m;
  const int n = std::clamp(tracks.count, 0, kMaxTracks);
  for (int i = 0; i < n; ++i) {
    const FeatureTrack& t = tracks.tracks[static_cast<std::size_t>(i)];
    etde_msg_FeatureTrack& w = storage[static_cast<std::size_t>(i)];
    w.id = t.id;
    w.kind = ToWire(t.kind);
    w.status = ToWire(t.status);
    w.first_seen_odometer_m = t.first_seen_odometer_m;
    w.last_seen_odometer_m = t.last_seen_odometer_m;
    w.detections = t.detections;
    w.theta = ValueToWire(t.theta);
    w.radius = ValueToWire(t.radius);
    w.distance = ValueToWire(t.distance);
    w.length = ValueToWire(t.length);
  }
  msg.tracks._buffer = storage.data();
  msg.tracks._length = static_cast<std::uint32_t>(n);
  msg.tracks._maximum = static_cast<std::uint32_t>(kMaxTracks);
  msg.tracks._release = false;
}

FeatureTracks TracksFromWire(const etde_msg_FeatureTracks& msg) {
  FeatureTracks tracks;
  tracks.frame_index = msg.frame_index;
  tracks.odometer_m = msg.odometer_m;
  const auto n = std::min<std::uint32_t>(msg.tracks._length, kMaxTracks);
  for (std::uint32_t i = 0; i < n; ++i) {
    const etde_msg_FeatureTrack& w = msg.tracks._buffer[i];
    FeatureTrack& t = tracks.tracks[i];
    t.id = w.id;
    t.kind = FromWire(w.kind);
    t.status = FromWire(w.status);
    t.first_seen_odometer_m = w.first_seen_odometer_m;
    t.last_seen_odometer_m = w.last_seen_odometer_m;
    t.detections = w.detections;
    t.theta = ValueFromWire(w.theta);
    t.radius = ValueFromWire(w.radius);
    t.distance = ValueFromWire(w.distance);
    t.length = ValueFromWire(w.length);
  }
  tracks.count = static_cast<int>(n);
  return tracks;
}

void PreviewToWire(const PreviewCloud& preview, std::int64_t publish_ns,
                   etde_msg_PreviewCloud& msg) {
  msg.frame_index = preview.frame_index;
  msg.stamp_ns = preview.stamp_ns;
  msg.has_stamp = preview.has_stamp;
  msg.publish_ns = publish_ns;
  msg.odometer_m = preview.odometer_m;
  msg.band_near_m = preview.band_near_m;
  msg.band_far_m = preview.band_far_m;
  msg.band_points = preview.band_points;
  msg.stride = preview.stride;
  static_assert(sizeof(PointXYZI) == 4 * sizeof(float));
  const std::size_t n = std::min<std::size_t>(preview.points.size(), kMaxPreviewPoints);
  msg.xyzi._buffer = const_cast<float*>(reinterpret_cast<const float*>(preview.points.data()));
  msg.xyzi._length = static_cast<std::uint32_t>(4 * n);
  msg.xyzi._maximum = msg.xyzi._length;
  msg.xyzi._release = false;
}

PreviewCloud PreviewFromWire(const etde_msg_PreviewCloud& msg) {
  PreviewCloud p;
  p.frame_index = msg.frame_index;
  p.stamp_ns = msg.stamp_ns;
  p.has_stamp = msg.has_stamp;
  p.odometer_m = msg.odometer_m;
  p.band_near_m = msg.band_near_m;
  p.band_far_m = msg.band_far_m;
  p.band_points = msg.band_points;
  p.stride = msg.stride;
  const std::size_t n = msg.xyzi._length / 4;
  p.points.resize(n);
  const float* f = msg.xyzi._buffer;
  for (std::size_t i = 0; i < n; ++i)
    p.points[i] = {f[4 * i], f[4 * i + 1], f[4 * i + 2], f[4 * i + 3]};
  return p;
}

}  // namespace etde::dds
