// The whole RT-ETDE framework in one process (Fig. 4): pose → partition → EDE + TDE → report,
// then the report into the feature tracker (feature_tracker.h).
// The offline runner, the evaluation and the benchmarks use this; the DDS components run the
// same stages in separate processes and must produce the same reports.
//
// The pose range of frame k comes from the PoseRangePolicy fed the fused reports of frames
// ≤ k−1 and frame k's metadata only (what the DDS ETDE process knows when frame k arrives); when
// it says hold, the last trusted fitted pose stands in for this frame's fit (and the report is
// marked pose_held).
#pragma once

#include "etde/elbow_estimator.h"
#include "etde/estimates.h"
#include "etde/feature_aware_pose.h"
#include "etde/feature_tracker.h"
#include "etde/frame.h"
#include "etde/params.h"
#include "etde/partition.h"
#include "etde/tee_estimator.h"

namespace etde {

class EtdePipeline {
 public:
  explicit EtdePipeline(const Params& params);
  // Allocation-free in steady state; the report stays valid until the next call.
  const FrameReport& Process(const Frame& frame);
  // What the pose range policy decided for the last processed frame (diagnostics).
  const PoseRangeDecision& pose_range() const { return pose_.decision(); }
  // The tracked features after the last processed frame (FeatureTracker fed every report).
  const FeatureTracks& tracks() const { return tracker_.tracks(); }

 private:
  FeatureAwarePoseEstimator pose_;
  EtdePartitioner partitioner_;
  ElbowEstimator elbow_;
  TeeEstimator tee_;
  FeatureTracker tracker_;
  ElbowWorkItem elbow_item_;
  TeeWorkItem tee_item_;
  FrameReport report_;
};

}  // namespace etde
