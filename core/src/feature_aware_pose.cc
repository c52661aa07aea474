#include "etde/feature_aware_pose.h"

namespace etde {

FeatureAwarePoseEstimator::FeatureAwarePoseEstimator(const Params& params)
    : fit_(params), policy_(params), navigator_(params) {
  decision_.range = {params.bands.pose_near_m, params.bands.pose_far_m};
  decision_.etde_near_m = params.bands.etde_near_m;
}

const PoseResult& FeatureAwarePoseEstimator::Estimate(const Frame& frame) {
  decision_ = policy_.RangeFor(frame.meta);  // from the reports of earlier frames only
  const BendReport& bend = navigator_.Update(frame.meta);
  if (bend.state == BendState::kInside && has_trusted_) {  // carried along the torus
    held_ = true;
    navigator_.MeasureInside(frame, trusted_.pose);
    return trusted_;
  }
  held_ = decision_.hold() && has_trusted_;
  if (held_) return trusted_;
  const PoseResult& fitted = fit_.Estimate(frame, decision_.range);  // §4.1
  if (fitted.ok()) {
    trusted_ = fitted;
    has_trusted_ = true;
    navigator_.Reacquired();  // leaving the bend: the straight pipe is back
  }
  return fitted;
}

void FeatureAwarePoseEstimator::Reset() {
  fit_.Reset();
  policy_.Reset();
  navigator_.Reset();
  has_trusted_ = false;
  held_ = false;
}

}  // namespace etde
