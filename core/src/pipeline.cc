#include "etde/pipeline.h"

#include "etde/bend_navigator.h"

namespace etde {

EtdePipeline::EtdePipeline(const Params& params)
    : pose_(params), partitioner_(params), elbow_(params), tee_(params), tracker_(params) {
  partitioner_.ReserveWorkItems(elbow_item_, tee_item_);
}

const FrameReport& EtdePipeline::Process(const Frame& frame) {
  report_.pose = pose_.Estimate(frame);  // §4.1, in the range the reports so far allow
  partitioner_.Partition(frame, report_.pose, pose_.decision().etde_near_m, elbow_item_,
                         tee_item_);                         // §5 work items
  const ElbowEstimate& elbow = elbow_.Process(elbow_item_);  // §4.2, §4.3
  const TeeEstimate& tee = tee_.Process(tee_item_);          // §4.2, §4.4
  report_.frame_index = frame.meta.index;
  report_.stamp_ns = frame.meta.stamp_ns;
  report_.odometer_m = frame.meta.odometer_m;
  report_.pose_held = pose_.held();
  report_.elbow = elbow;  // optional<> holds the value in place: no allocation
  report_.tee = tee;
  report_.pipe_type = Classify(&elbow, &tee);  // §4.2: the elbow has priority
  report_.degraded = false;
  ApplyBend(pose_.bend(), report_);  // inside the bend: the navigator's values
  pose_.Observe(report_);
  tracker_.Update(report_);  // as etde-pose does with every fused report
  return report_;
}

}  // namespace etde
