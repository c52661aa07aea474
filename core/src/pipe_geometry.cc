// Small geometric helpers of the pose and estimate types.
#include <cmath>

#include "etde/estimates.h"
#include "etde/pipe_pose.h"
#include "etde/work_items.h"

namespace etde {

namespace {

// Radius of an ellipse with semi-axes a (at angle psi) and b, in direction theta (polar form).
double EllipseRadius(double a, double b, double psi, double theta) {
  const double c = std::cos(theta - psi);
  const double s = std::sin(theta - psi);
  return a * b / std::sqrt(b * b * c * c + a * a * s * s);
}

}  // namespace

double PipeSection::WallRadius(double theta) const {
  return EllipseRadius(0.5 * d_max, 0.5 * d_min, ovality_angle, theta);
}

double PipePose::WallRadius(double theta) const {
  return PipeSection{d_max, d_min, ovality_angle}.WallRadius(theta);
}

std::string_view ToString(PoseStatus status) {
  switch (status) {
    case PoseStatus::kOk:
      return "ok";
    case PoseStatus::kTooFewPoints:
      return "too_few_points";
    case PoseStatus::kNoConvergence:
      return "no_convergence";
    case PoseStatus::kImplausibleDiameter:
      return "implausible_diameter";
    case PoseStatus::kTooManyOutliers:
      return "too_many_outliers";
    case PoseStatus::kNoGravity:
      return "no_gravity";
  }
  return "unknown";
}

std::string_view ToString(PipeType type) {
  switch (type) {
    case PipeType::kStraight:
      return "straight";
    case PipeType::kElbow:
      return "elbow";
    case PipeType::kTee:
      return "tee";
  }
  return "unknown";
}

PipeType Classify(const ElbowEstimate* elbow, const TeeEstimate* tee) {
  if (elbow != nullptr && elbow->detected) return PipeType::kElbow;
  if (tee != nullptr && tee->detected) return PipeType::kTee;
  return PipeType::kStraight;
}

}  // namespace etde
