#include "etde/elbow_estimator.h"

#include "etde/wall_model.h"

namespace etde {

ElbowEstimator::ElbowEstimator(const Params& params)
    : params_(params),
      detector_(params.detection, params.point_skip),
      direction_(params),
      tangent_(params),
      length_(params) {}

const ElbowEstimate& ElbowEstimator::Process(const ElbowWorkItem& item) {
  result_ = ElbowEstimate{};
  result_.frame_index = item.header.frame_index;
  if (!item.header.pose_ok) return result_;  // no straight-pipe model: nothing to judge

  const EllipticWall wall(item.header.pipe);
  detector_.Count(item.points, wall);  // §4.2
  result_.coverage = detector_.Coverage();
  result_.detected = detector_.ElbowDetected();
  if (!result_.detected) return result_;  // estimation runs only on a detection (§4.2)

  result_.theta = direction_.Estimate(item.points, wall);  // §4.3.1
  if (!result_.theta) return result_;
  // r_E: the fitted wall radius in the elbow direction, or Table 4's fixed value.
  const double r_e = params_.elbow.pipe_radius_source == PipeRadiusSource::kMeasured
                         ? item.header.pipe.WallRadius(*result_.theta)
                         : params_.elbow.pipe_radius_m;
  const std::optional<ElbowTangent> tangent =
      tangent_.Estimate(item.points, wall, *result_.theta, r_e);  // §4.3.2
  if (!tangent) return result_;
  result_.radius = tangent->radius;
  result_.distance = tangent->start_x;  // §4.3.3: Δx_E = x_SE
  result_.length = length_.Estimate(item.points, *result_.theta, *tangent);  // §4.3.4
  return result_;
}

}  // namespace etde
