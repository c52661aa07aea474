// Partition of the ETDE band into the elbow and tee work items (§4.2, §5 "extracts and sends
// the points to EDE and TDE").
#pragma once

#include <memory>

#include "etde/frame.h"
#include "etde/multipath_bias.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"
#include "etde/work_items.h"

namespace etde {

class EtdePartitioner {
 public:
  explicit EtdePartitioner(const Params& params);
  // Reserve the capacity of work items that will be filled by Partition (call once).
  void ReserveWorkItems(ElbowWorkItem& elbow, TeeWorkItem& tee) const;
  // Fills both work items from `frame` under trusted `pose`, from the configured ETDE band
  // (bands.etde_near_m..etde_far_m). Allocation-free.
  void Partition(const Frame& frame, const PoseResult& pose, ElbowWorkItem& elbow,
                 TeeWorkItem& tee) const;
  // The same with the band's near end at `etde_near_m` instead (PoseRangeDecision::etde_near_m:
  // nearer while an elbow ahead is predicted nearer than etde_near_m; EDE's bands cover X down to
  // min(pose_near_m, etde_near_m)).
  void Partition(const Frame& frame, const PoseResult& pose, double etde_near_m,
                 ElbowWorkItem& elbow, TeeWorkItem& tee) const;

 private:
  Params params_;
  // pose.multipath_albedo > 0: the ETDE band's points get the pose fit's multipath correction;
  // the table follows the work item's pipe radius (mutable: a cache of the radius).
  mutable std::unique_ptr<StraightPipeMultipathBias> multipath_;
};

}  // namespace etde
