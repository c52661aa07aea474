#include "etde/partition.h"

#include <algorithm>

#include "etde/point_skip.h"
#include "etde/scs_transform.h"
#include "etde/wall_model.h"

namespace etde {

EtdePartitioner::EtdePartitioner(const Params& params) : params_(params) {
  if (params.pose.residual == PoseResidual::kAlongRay && params.pose.multipath_albedo > 0.0) {
    multipath_ = std::make_unique<StraightPipeMultipathBias>(
        params.camera, params.pose.multipath_albedo, params.pose.multipath_frequency_1_hz,
        params.pose.multipath_frequency_2_hz);
  }
}

void EtdePartitioner::ReserveWorkItems(ElbowWorkItem& elbow, TeeWorkItem& tee) const {
  // At most the points the skipping selects from a full frame survive it (§5, point_skip.h).
  const std::size_t capacity =
      MakePointSkipPattern(params_.point_skip, params_.camera.width, params_.camera.height).count();
  elbow.points.Reserve(capacity);
  tee.points.Reserve(capacity);
}

void EtdePartitioner::Partition(const Frame& frame, const PoseResult& pose, ElbowWorkItem& elbow,
                                TeeWorkItem& tee) const {
  Partition(frame, pose, params_.bands.etde_near_m, elbow, tee);
}

void EtdePartitioner::Partition(const Frame& frame, const PoseResult& pose, double etde_near_m,
                                ElbowWorkItem& elbow, TeeWorkItem& tee) const {
  WorkItemHeader header;
  header.frame_index = frame.meta.index;
  header.stamp_ns = frame.meta.stamp_ns;
  header.odometer_m = frame.meta.odometer_m;
  header.pose_ok = pose.ok();
  header.pipe = PipeSection{pose.pose.d_max, pose.pose.d_min, pose.pose.ovality_angle};
  elbow.header = header;
  tee.header = header;
  elbow.points.Clear();
  tee.points.Clear();
  if (!pose.ok()) return;  // untrusted pose: empty items, EDE/TDE report nothing

  // The elbow path gets every skipped point of the ETDE band (its direction needs whole rings);
  // the tee path only the outer outliers (§4.2: a tee makes no inner outliers).
  if (multipath_) multipath_->FollowRadius(0.25 * (pose.pose.d_max + pose.pose.d_min));
  TransformToScs(frame, pose.pose, params_.point_skip, etde_near_m, params_.bands.etde_far_m,
                 elbow.points, multipath_.get());
  const EllipticWall wall(header.pipe);
  const double margin = params_.detection.wall_margin_m;
  for (const ScsPoint& p : elbow.points)
    if (wall.RadialOffset(p.y, p.z) > margin) tee.points.Push(p);
}

}  // namespace etde
