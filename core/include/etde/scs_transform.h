// Transform of camera points into the SCS with point skipping N_p (§4.1 end, §5).
#pragma once

#include <cstddef>

#include "etde/frame.h"
#include "etde/pipe_pose.h"
#include "etde/scs_cloud.h"

namespace etde {

// Appends every `point_skip`-th point of `frame` (indices 0, N_p, 2·N_p, ... of the row-major
// buffer, §5) that is valid and whose SCS x lies in [x_min, x_max) to `out` (cleared first), in
// index order. Never allocates: points beyond out.capacity() are counted as dropped.
// (Measured alternative, not adopted because other parts' expectations use this index stride:
// a 2-D pattern of every 4th row × every 2nd column reads a quarter of the frame's memory and
// made the transform of a DRAM-cold 640×480 frame ~3× faster.)
void TransformToScs(const Frame& frame, const PipePose& pose, int point_skip, double x_min,
                    double x_max, ScsCloud& out);

}  // namespace etde
