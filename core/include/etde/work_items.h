// What the ETDE process hands to EDE and TDE for one frame (§5, Fig. 14): compact SCS point
// lists plus the straight-pipe model they are judged against. These map 1:1 onto the DDS
// work-item topics.
#pragma once

#include <cstdint>

#include "etde/pipe_pose.h"
#include "etde/scs_cloud.h"

namespace etde {

// The straight-pipe model EDE/TDE need: the elliptic cross-section in the SCS Y-Z plane.
struct PipeSection {
  double d_max = 0.0;
  double d_min = 0.0;
  double ovality_angle = 0.0;             // direction of D_max, atan2(z, y)
  double WallRadius(double theta) const;  // elliptic wall radius at direction theta
};

struct WorkItemHeader {
  std::uint64_t frame_index = 0;
  std::int64_t stamp_ns = 0;
  double odometer_m = 0.0;
  // False when the frame's pose was not trusted: the points are then empty and EDE/TDE report
  // "not detected" with every parameter unknown.
  bool pose_ok = false;
  PipeSection pipe;
};

// Elbow path (§4.2–§4.3): every (skipped) point of the ETDE band; direction needs whole rings.
struct ElbowWorkItem {
  WorkItemHeader header;
  ScsCloud points;
};

// Tee path (§4.2, §4.4): the outer outliers of the ETDE band, with intensity.
struct TeeWorkItem {
  WorkItemHeader header;
  ScsCloud points;
};

}  // namespace etde
