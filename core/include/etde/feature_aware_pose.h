// The ETDE process's pose step with the feature-aware pose range (PoseRangePolicy): per frame,
// the policy's decision from the reports of earlier frames, then either the §4.1 fit in the
// decided range or — while the policy holds — the last trusted fitted pose. Inside an elbow
// (BendNavigator: the odometer past the estimated S_E, before its estimated end) no straight
// pipe is in view: the last trusted pose is carried along the torus instead of a fit (held), and
// the navigator measures l_E from inside; after the bend the configured range is fitted again
// and the first trusted fit closes the bend (re-acquisition).
// One class for EtdePipeline (offline, evaluation) and the DDS ETDE process (etde-pose), so the
// two produce the same pose for the same frames and reports.
#pragma once

#include "etde/bend_navigator.h"
#include "etde/estimates.h"
#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"
#include "etde/pose_estimator.h"
#include "etde/pose_range_policy.h"

namespace etde {

class FeatureAwarePoseEstimator {
 public:
  explicit FeatureAwarePoseEstimator(const Params& params);

  // Feed every fused report in frame order (see PoseRangePolicy::Observe).
  void Observe(const FrameReport& report) {
    policy_.Observe(report);
    navigator_.Observe(report);
  }
  // The pose of `frame`: fitted in the decided range, or the held one. Allocation-free; the
  // result stays valid until the next call.
  const PoseResult& Estimate(const Frame& frame);
  // Whether the last Estimate returned the held pose instead of a fit.
  bool held() const { return held_; }
  // The policy's decision for the last frame (its etde_near_m is the partition's near end).
  const PoseRangeDecision& decision() const { return decision_; }
  // The bend state of the last frame (BendNavigator); apply it to the frame's fused report with
  // ApplyBend.
  const BendReport& bend() const { return navigator_.report(); }
  // Forget the warm start, the prediction and the held pose (a gap or restart in the stream).
  void Reset();

 private:
  PipePoseEstimator fit_;
  PoseRangePolicy policy_;
  BendNavigator navigator_;
  PoseRangeDecision decision_;
  PoseResult trusted_;  // the last trusted fitted pose (what a hold keeps)
  bool has_trusted_ = false;
  bool held_ = false;
};

}  // namespace etde
