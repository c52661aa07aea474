#include "etde/bend_navigator.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "etde/elbow_plane.h"
#include "etde/elbow_tangent.h"
#include "etde/point_skip.h"
#include "etde/scs_transform.h"

namespace etde {

std::string_view ToString(BendState state) {
  switch (state) {
    case BendState::kNone:
      return "none";
    case BendState::kApproaching:
      return "approaching";
    case BendState::kInside:
      return "inside";
    case BendState::kLeaving:
      return "leaving";
  }
  return "?";
}

BendNavigator::BendNavigator(const Params& params) : params_(params), length_(params) {
  slab_.reserve(
      MakePointSkipPattern(params.point_skip, params.camera.width, params.camera.height).count());
}

void BendNavigator::ForgetEvidence() {
  start_n_ = theta_n_ = radius_n_ = outside_length_n_ = 0;
  start_sum_ = theta_sin_ = theta_cos_ = radius_sum_ = outside_length_sum_ = 0.0;
}

void BendNavigator::Reset() {
  ForgetEvidence();
  has_observed_ = false;
  state_ = BendState::kNone;
  inside_length_n_ = 0;
  inside_length_sum_ = 0.0;
  report_ = BendReport{};
}

void BendNavigator::Observe(const FrameReport& report) {
  if (has_observed_ && report.frame_index <= last_observed_frame_) return;  // stale or repeated
  has_observed_ = true;
  last_observed_frame_ = report.frame_index;
  // Evidence comes from the straight pipe only: inside and after the bend the elbow values are
  // the navigator's own (ApplyBend) or belong to what follows.
  if (state_ == BendState::kInside || state_ == BendState::kLeaving) return;
  if (report.bend.state == BendState::kInside || report.bend.state == BendState::kLeaving) return;
  if (!report.pose.ok()) return;
  last_pose_ = report.pose.pose;  // the attitude in the pipe the wheel path depends on
  if (report.pipe_type != PipeType::kElbow || !report.elbow) return;
  const ElbowEstimate& e = *report.elbow;
  if (!e.distance) return;  // without Δx_E nothing places the bend
  start_sum_ += report.odometer_m + *e.distance;
  ++start_n_;
  last_evidence_odometer_m_ = report.odometer_m;
  if (e.theta) {
    theta_sin_ += std::sin(*e.theta);
    theta_cos_ += std::cos(*e.theta);
    ++theta_n_;
  }
  if (e.radius && *e.radius > 0.0) {
    radius_sum_ += *e.radius;
    ++radius_n_;
  }
  if (e.length && *e.length > 0.0) {
    outside_length_sum_ += *e.length;
    ++outside_length_n_;
  }
}

double BendNavigator::WheelPathFactor() const {
  if (!params_.bend.wheel_path) return 1.0;
  // ω: the wheel's contact direction in the SCS Y–Z plane under the last straight-pipe pose.
  const double w = params_.bend.wheel_angle;
  const Eigen::Vector3d wheel =
      last_pose_.Rotation() * Eigen::Vector3d(0.0, std::cos(w), std::sin(w));
  if (!(std::hypot(wheel.y(), wheel.z()) > 1e-6)) return 1.0;
  const double omega = std::atan2(wheel.z(), wheel.y());
  const double r = last_pose_.WallRadius(theta_);
  const double path = radius_ - r * std::cos(omega - theta_);
  if (!(path > 0.1 * radius_)) return 1.0;  // implausible (r close to R_E): leave it
  return radius_ / path;
}

const BendReport& BendNavigator::Update(const FrameMeta& meta) {
  if (!params_.bend.enabled) return report_;  // always none
  double odometer = meta.odometer_m;
  if (state_ == BendState::kNone || state_ == BendState::kApproaching) {
    state_ = BendState::kNone;
    const double stale = params_.bands.etde_far_m + params_.elbow.xband_width_m;
    if (start_n_ > 0 && odometer - last_evidence_odometer_m_ > stale) ForgetEvidence();
    if (start_n_ >= kMinStartFrames && theta_n_ > 0 && radius_n_ > 0) {
      const double start = start_sum_ / start_n_;
      if (odometer < start) {
        state_ = BendState::kApproaching;
      } else {  // entering: freeze the bend's parameters
        state_ = BendState::kInside;
        start_odometer_m_ = start;
        theta_ = std::atan2(theta_sin_, theta_cos_);
        radius_ = radius_sum_ / radius_n_;
        factor_ = WheelPathFactor();
        inside_length_n_ = 0;
        inside_length_sum_ = 0.0;
      }
    }
  }
  if (state_ == BendState::kInside || state_ == BendState::kLeaving) {
    // The centreline arc since S_E from the odometer (wheel path corrected, see BendParams),
    // kept as S_E + arc.
    odometer = start_odometer_m_ + (meta.odometer_m - start_odometer_m_) * factor_;
  }
  last_odometer_m_ = odometer;
  if (state_ == BendState::kInside) {
    const double arc = odometer - start_odometer_m_;
    const double end = inside_length_n_ > 0    ? inside_length_sum_ / inside_length_n_
                       : outside_length_n_ > 0 ? outside_length_sum_ / outside_length_n_
                                               : std::numbers::pi * radius_;
    // Leave one δ_xE (the deviation test's band) before the estimated end: a report that says
    // "inside" past the true end classifies straight pipe elbow, while fitting the straight
    // pipe a little early only costs fits of the bend's last part (tried again every frame).
    if (arc >= end - params_.elbow.xband_width_m) state_ = BendState::kLeaving;
  }
  Fill(odometer);
  return report_;
}

void BendNavigator::Fill(double odometer_m) {
  report_ = BendReport{};
  report_.state = state_;
  if (state_ == BendState::kNone) return;
  if (state_ == BendState::kApproaching) {
    report_.start_distance_m = start_sum_ / start_n_ - odometer_m;
    report_.theta = std::atan2(theta_sin_, theta_cos_);
    report_.radius = radius_sum_ / radius_n_;
    if (outside_length_n_ > 0) report_.length = outside_length_sum_ / outside_length_n_;
    return;
  }
  report_.arc_m = odometer_m - start_odometer_m_;
  report_.theta = theta_;
  report_.radius = radius_;
  if (inside_length_n_ > 0) {
    report_.length = inside_length_sum_ / inside_length_n_;
  } else if (outside_length_n_ > 0) {
    report_.length = outside_length_sum_ / outside_length_n_;
  }
  if (state_ == BendState::kInside && report_.length)
    report_.remaining_m = std::max(0.0, *report_.length - *report_.arc_m);
}

void BendNavigator::MeasureInside(const Frame& frame, const PipePose& carried) {
  if (!params_.bend.enabled || state_ != BendState::kInside || !report_.arc_m) return;
  const double big_r = radius_;
  const double arc = *report_.arc_m;
  const double phi = arc / big_r;  // the turn so far
  const double cphi = std::cos(phi), sphi = std::sin(phi);
  const double ct = std::cos(theta_), st = std::sin(theta_);
  const Eigen::Matrix3d rot = carried.Rotation();
  const double r_e = params_.elbow.pipe_radius_source == PipeRadiusSource::kMeasured
                         ? carried.WallRadius(theta_)
                         : params_.elbow.pipe_radius_m;
  const double slab = params_.elbow.plane_distance_m;
  const Eigen::Vector3d t = carried.Translation();
  // d = n_d · (R p + t), n_d = (0, −sin θ_E, cos θ_E): the distance off the elbow plane (the turn
  // keeps it). Only the points within δ_dE of the plane take part, so d of every skipped point is
  // computed first in float32 (a vectorised row, as in TransformToScs) with a margin, and the rest
  // (in double, as the test needs) only for those that pass (a fifth of them inside a 90° bend).
  const Eigen::Vector3d n_d(0.0, -st, ct);
  const Eigen::Vector3d row = rot.transpose() * n_d;
  const double offset = n_d.dot(t);
  const float margin = 1e-3f;  // far above float32's error on |d| of a point within 10 m
  const float lo = static_cast<float>(-slab - offset) - margin;
  const float hi = static_cast<float>(slab - offset) + margin;
  slab_.clear();
  double sum_tube = 0.0;
  ForEachPointInRowRange(
      frame, params_.point_skip, row.cast<float>(), lo, hi, [&](const PointXYZI& p, float) {
        const Eigen::Vector3d a = rot * Eigen::Vector3d(p.x, p.y, p.z) + t;
        const double d = -a.y() * st + a.z() * ct;  // off the elbow plane (the turn keeps it)
        if (std::abs(d) >= slab) return;            // δ_dE slab
        const double xl = a.x();
        const double ul = a.y() * ct + a.z() * st;
        const double x = big_r * sphi + xl * cphi - ul * sphi;
        const double u = big_r * (1.0 - cphi) + xl * sphi + ul * cphi;
        if (slab_.size() == slab_.capacity()) return;  // cannot happen: one slot per skipped point
        slab_.push_back({x, u});
        sum_tube += std::sqrt(std::max(0.0, r_e * r_e - d * d));
      });
  if (slab_.empty()) return;
  ElbowTangent torus;  // the torus as estimated: S_E at x = 0
  torus.radius = big_r;
  torus.start_x = 0.0;
  torus.tube_radius = sum_tube / static_cast<double>(slab_.size());
  const std::optional<double> length = length_.EstimateInPlane(slab_, torus);  // §4.3.4
  // The end lies ahead of the camera (a band's width of slack) and within half a turn.
  if (!length || !(*length > arc - params_.elbow.xband_width_m) ||
      !(*length < std::numbers::pi * big_r))
    return;
  inside_length_sum_ += *length;
  ++inside_length_n_;
  Fill(last_odometer_m_);
}

void BendNavigator::Reacquired() {
  if (state_ != BendState::kLeaving) return;
  state_ = BendState::kNone;
  ForgetEvidence();
  inside_length_n_ = 0;
  inside_length_sum_ = 0.0;
  report_ = BendReport{};
}

void ApplyBend(const BendReport& bend, FrameReport& report) {
  report.bend = bend;
  if (bend.state != BendState::kInside) return;
  ElbowEstimate e = report.elbow.value_or(ElbowEstimate{});
  e.frame_index = report.frame_index;
  e.theta = bend.theta;
  e.radius = bend.radius;
  e.distance = bend.arc_m ? std::optional<double>(-*bend.arc_m) : std::nullopt;
  e.length = bend.length;
  report.elbow = e;
  report.pipe_type = PipeType::kElbow;
}

}  // namespace etde
