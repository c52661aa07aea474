#include "etde/feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace etde {
namespace {

constexpr int kTheta = 0;
constexpr int kRadius = 1;
constexpr int kDistance = 2;
constexpr int kLength = 3;

double WrapAngle(double a) {
  double w = std::remainder(a, 2.0 * std::numbers::pi);  // [−π, π]
  if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
  return w;
}

const SigmaModel& ModelOf(const TrackerParams& p, TrackKind kind, int parameter) {
  const bool elbow = kind == TrackKind::kElbow;
  switch (parameter) {
    case kTheta:
      return elbow ? p.elbow_theta : p.tee_theta;
    case kRadius:
      return elbow ? p.elbow_radius : p.tee_radius;
    case kDistance:
      return elbow ? p.elbow_distance : p.tee_distance;
    default:
      return elbow ? p.elbow_length : p.tee_length;
  }
}

// σ_floor in the parameter's unit (relative models scale with the value).
double FloorOf(const TrackerParams& p, TrackKind kind, int parameter, double value) {
  const double f = ModelOf(p, kind, parameter).floor;
  return parameter == kRadius || parameter == kLength ? f * std::abs(value) : f;
}

TrackedValue Output(bool known, double value, double p, double floor, int fused, int rejected) {
  TrackedValue v;
  v.known = known;
  if (!known) return v;
  v.value = value;
  v.sigma = std::sqrt(p + floor * floor);
  v.fused = fused;
  v.rejected = rejected;
  return v;
}

}  // namespace

std::string_view ToString(TrackKind kind) {
  return kind == TrackKind::kElbow ? "elbow" : "tee";
}

std::string_view ToString(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTentative:
      return "tentative";
    case TrackStatus::kConfirmed:
      return "confirmed";
    case TrackStatus::kClosed:
      return "closed";
  }
  return "tentative";
}

FeatureTracker::FeatureTracker(const Params& params)
    : p_(params.tracker), etde_far_m_(params.bands.etde_far_m) {
  // The χ² quantile (one degree of freedom) of the probability of ±gate_sigma: gate_sigma².
  gate_ = p_.gate_sigma * p_.gate_sigma;
}

void FeatureTracker::Reset() {
  for (Slot& s : slots_) s = Slot{};
  out_ = FeatureTracks{};
}

double FeatureTracker::SigmaOf(const Measurement& meas, int parameter, double d,
                               double value) const {
  constexpr double kExtentOffsetM = 0.05;
  const SigmaModel& m = ModelOf(p_, meas.kind, parameter);
  double sigma = (m.sigma + m.sigma_per_m * std::max(d, 0.0) +
                  m.sigma_edge / (std::max(meas.extent, 0.0) + kExtentOffsetM)) *
                 meas.quality;
  if (parameter == kRadius || parameter == kLength) sigma *= std::abs(value);
  return std::max(sigma, 1e-9);
}

void FeatureTracker::RemoveBias(const Measurement& meas, int parameter,
                                std::optional<double>& z) const {
  if (!z) return;
  constexpr double kExtentOffsetM = 0.05;  // as in SigmaOf
  const SigmaModel& m = ModelOf(p_, meas.kind, parameter);
  const double bias = m.bias + m.bias_edge / (std::max(meas.extent, 0.0) + kExtentOffsetM);
  // Relative models: the error is relative to the estimate, e = (z − truth) / z.
  *z -= parameter == kRadius || parameter == kLength ? bias * *z : bias;
}

void FeatureTracker::Predict(Slot& slot, double odometer_m) const {
  if (slot.start.known) {
    const double q = p_.odometry_sigma_per_m * p_.odometry_sigma_per_m;
    slot.start.p += q * std::abs(odometer_m - slot.last_odometer_m);
  }
  slot.last_odometer_m = odometer_m;
}

double FeatureTracker::PredictedDistance(const Slot& slot, double odometer_m) const {
  return slot.start.x - odometer_m;
}

// The camera is at or inside the feature: from min_update_distance_m before its start to the
// end the track assumes (the same as the closing rule, without the margin).
bool FeatureTracker::Inside(const Slot& slot, double odometer_m) const {
  return slot.start.known && PredictedDistance(slot, odometer_m) < p_.min_update_distance_m;
}

// The extent the track assumes for its feature along X_S from its start: the tracked length,
// else a quarter turn of an elbow of known radius, else 0 (as the closing rule).
double FeatureTracker::Extent(const Slot& slot) const {
  if (slot.length.known) return slot.length.x;
  if (slot.radius.known && slot.track.kind == TrackKind::kElbow)
    return slot.radius.x * std::numbers::pi / 2.0;
  return 0.0;
}

int FeatureTracker::Associate(const Measurement& m) const {
  int best = -1;
  double best_d2 = 0.0;
  // Detections gated out of every track whose start still lies within a track's own extent:
  // two features of a kind cannot overlap (a second tee's opening starts at or past the first
  // one's E_T, a second elbow at or past the first one's end), so such a detection is that
  // feature with an outlying Δx, not a new one. It goes to the track (whose fusion gates then
  // reject the outlying parameter) instead of opening a second track that would take the
  // feature's next detections (issue 11: one tee showed as a confirmed and tentative tracks).
  int overlapping = -1;
  double overlapping_nu = 0.0;
  for (int i = 0; i < kMaxTracks; ++i) {
    const Slot& s = slots_[static_cast<std::size_t>(i)];
    if (!s.used || s.track.kind != m.kind) continue;
    // The camera is at or inside this feature: whatever is detected of its kind is this one seen
    // from too near (not fused), unless it lies clearly beyond the feature's assumed end.
    if (Inside(s, m.odometer_m)) {
      const double pred = PredictedDistance(s, m.odometer_m);
      if (!m.distance || *m.distance < pred + Extent(s) + p_.close_margin_m) return i;
      continue;
    }
    // The Mahalanobis distance of the detection's Δx to the track's prediction, gated. Without
    // Δx on either side θ only ranks the candidates, ungated: a detection that lacks Δx has too
    // little of the feature in view for its θ to tell features apart (measured: 4° apart on
    // consecutive frames of one elbow at 160 × 120), and gating it would split one feature in
    // two. Nothing to compare at all: the track of its kind takes it.
    double d2 = 0.0;
    if (m.distance && s.start.known) {
      const double nu = *m.distance - PredictedDistance(s, m.odometer_m);
      const double sigma = SigmaOf(m, kDistance, *m.distance, 1.0);
      const double floor = FloorOf(p_, m.kind, kDistance, 1.0);
      d2 = nu * nu / (s.start.p + floor * floor + sigma * sigma);
      if (d2 > gate_) {
        if (std::abs(nu) < Extent(s) && (overlapping < 0 || std::abs(nu) < overlapping_nu)) {
          overlapping = i;
          overlapping_nu = std::abs(nu);
        }
        continue;
      }
    } else if (m.theta && s.theta.known) {
      const double nu = WrapAngle(*m.theta - s.theta.x);
      const double d = m.distance ? *m.distance : PredictedDistance(s, m.odometer_m);
      const double sigma = SigmaOf(m, kTheta, d, 1.0);
      const double floor = FloorOf(p_, m.kind, kTheta, 1.0);
      d2 = nu * nu / (s.theta.p + floor * floor + sigma * sigma);
    }
    if (best < 0 || d2 < best_d2) {
      best = i;
      best_d2 = d2;
    }
  }
  return best >= 0 ? best : overlapping;
}

void FeatureTracker::Fuse(Slot& slot, const Measurement& m) {
  FeatureTrack& t = slot.track;
  ++t.detections;
  t.last_seen_odometer_m = m.odometer_m;
  if (t.status == TrackStatus::kTentative && t.detections >= p_.confirm_detections)
    t.status = TrackStatus::kConfirmed;
  if (Inside(slot, m.odometer_m)) return;  // associated, not fused

  const double pred = slot.start.known ? PredictedDistance(slot, m.odometer_m) : etde_far_m_;
  const double d = m.distance ? *m.distance : pred;
  auto fuse = [&](Filter& f, int parameter, std::optional<double> z_in, double offset) {
    if (!z_in || !std::isfinite(*z_in)) return;
    const double z = *z_in + offset;  // the filter's state: distance is fused as s = odo + Δx
    const double sigma = SigmaOf(m, parameter, d, *z_in);
    const double r = sigma * sigma;
    if (!f.known) {
      f = Filter{true, parameter == kTheta ? WrapAngle(z) : z, r, 1, f.rejected, 0};
      return;
    }
    const double nu = parameter == kTheta ? WrapAngle(z - f.x) : z - f.x;
    const double floor = FloorOf(p_, m.kind, parameter, f.x);
    if (nu * nu / (f.p + floor * floor + r) > gate_) {
      ++f.rejected;
      if (++f.rejected_in_row >= p_.max_rejections && f.rejected_in_row > f.fused) {
        // The track started from outliers: restart the parameter from the newest measurement.
        f = Filter{true, parameter == kTheta ? WrapAngle(z) : z, r, 1, f.rejected, 0};
      }
      return;
    }
    const double gain = f.p / (f.p + r);
    f.x += gain * nu;
    if (parameter == kTheta) f.x = WrapAngle(f.x);
    f.p = f.p * r / (f.p + r);
    ++f.fused;
    f.rejected_in_row = 0;
  };
  fuse(slot.theta, kTheta, m.theta, 0.0);
  fuse(slot.radius, kRadius, m.radius, 0.0);
  fuse(slot.start, kDistance, m.distance, m.odometer_m);
  fuse(slot.length, kLength, m.length, 0.0);
}

void FeatureTracker::Open(const Measurement& m) {
  Slot* free_slot = nullptr;
  for (Slot& s : slots_) {
    if (!s.used) {
      free_slot = &s;
      break;
    }
  }
  if (free_slot == nullptr) {
    // Full: replace the oldest tentative track; with none, the detection is not tracked.
    for (Slot& s : slots_) {
      if (s.track.status == TrackStatus::kTentative &&
          (free_slot == nullptr || s.track.id < free_slot->track.id))
        free_slot = &s;
    }
    if (free_slot == nullptr) return;
  }
  Slot& s = *free_slot;
  s = Slot{};
  s.used = true;
  s.track.id = next_id_++;
  s.track.kind = m.kind;
  s.track.first_seen_odometer_m = m.odometer_m;
  s.last_odometer_m = m.odometer_m;
  Fuse(s, m);
}

void FeatureTracker::Retire(double odometer_m) {
  for (Slot& s : slots_) {
    if (!s.used) continue;
    FeatureTrack& t = s.track;
    const double unseen = odometer_m - t.last_seen_odometer_m;
    if (t.status == TrackStatus::kTentative) {
      if (unseen > p_.tentative_timeout_m) s.used = false;
      continue;
    }
    if (s.start.known) {
      if (PredictedDistance(s, odometer_m) < -(Extent(s) + p_.close_margin_m))
        t.status = TrackStatus::kClosed;
    } else if (unseen > p_.lost_after_m) {
      t.status = TrackStatus::kClosed;
    }
  }
}

void FeatureTracker::Publish(std::uint64_t frame_index, double odometer_m) {
  out_.frame_index = frame_index;
  out_.odometer_m = odometer_m;
  out_.count = 0;
  // In order of id: slots are filled in any order, so pick ascending ids.
  std::uint32_t last = 0;
  for (int n = 0; n < kMaxTracks; ++n) {
    const Slot* next = nullptr;
    for (const Slot& s : slots_) {
      if (s.used && s.track.id > last && (next == nullptr || s.track.id < next->track.id))
        next = &s;
    }
    if (next == nullptr) break;
    last = next->track.id;
    const Slot& s = *next;
    const TrackKind kind = s.track.kind;
    FeatureTrack& t = out_.tracks[static_cast<std::size_t>(out_.count++)];
    t = s.track;
    t.theta = Output(s.theta.known, s.theta.x, s.theta.p, FloorOf(p_, kind, kTheta, s.theta.x),
                     s.theta.fused, s.theta.rejected);
    t.radius = Output(s.radius.known, s.radius.x, s.radius.p,
                      FloorOf(p_, kind, kRadius, s.radius.x), s.radius.fused, s.radius.rejected);
    t.distance = Output(s.start.known, PredictedDistance(s, odometer_m), s.start.p,
                        FloorOf(p_, kind, kDistance, 0.0), s.start.fused, s.start.rejected);
    t.length = Output(s.length.known, s.length.x, s.length.p,
                      FloorOf(p_, kind, kLength, s.length.x), s.length.fused, s.length.rejected);
  }
}

const FeatureTracks& FeatureTracker::Update(const FrameReport& report) {
  const double odo = report.odometer_m;
  for (Slot& s : slots_) {
    if (s.used && s.track.status == TrackStatus::kClosed) s.used = false;  // reported last frame
    if (s.used) Predict(s, odo);
  }
  if (p_.enabled) {
    const bool elbow = report.pipe_type == PipeType::kElbow && report.elbow;
    const bool tee = report.pipe_type == PipeType::kTee && report.tee;
    if (elbow || tee) {
      Measurement m;
      m.kind = elbow ? TrackKind::kElbow : TrackKind::kTee;
      if (elbow) {
        m.theta = report.elbow->theta;
        m.radius = report.elbow->radius;
        m.distance = report.elbow->distance;
        m.length = report.elbow->length;
      } else {
        m.theta = report.tee->theta;
        m.radius = report.tee->radius;
        m.distance = report.tee->distance;
        m.length = report.tee->length;
      }
      m.odometer_m = odo;
      // e: the ETDE band's extent beyond T_E (elbow) or E_T (tee), 0 when it cannot be placed.
      if (m.distance && m.radius && report.pose.ok()) {
        const double r = 0.25 * (report.pose.pose.d_max + report.pose.pose.d_min);
        const double far_point = elbow ? std::sqrt(r * r + 2.0 * *m.radius * r) : 2.0 * *m.radius;
        m.extent = std::max(etde_far_m_ - (*m.distance + far_point), 0.0);
      }
      // The estimator's mean error at this extent (calibrated), removed before anything
      // compares or fuses the values; θ has none.
      RemoveBias(m, kRadius, m.radius);
      RemoveBias(m, kDistance, m.distance);
      RemoveBias(m, kLength, m.length);
      const double rms = report.pose.ok() ? report.pose.rms_residual_m / p_.pose_rms_ref_m : 0.0;
      m.quality = std::sqrt(1.0 + rms * rms);
      const int i = Associate(m);
      if (i >= 0) {
        Fuse(slots_[static_cast<std::size_t>(i)], m);
      } else {
        Open(m);
      }
    }
  }
  Retire(odo);
  Publish(report.frame_index, odo);
  return out_;
}

}  // namespace etde
