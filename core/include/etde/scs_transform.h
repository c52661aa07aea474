// Transform of camera points into the SCS with point skipping N_p (§4.1 end, §5).
#pragma once

#include "etde/frame.h"
#include "etde/pipe_pose.h"
#include "etde/scs_cloud.h"

namespace etde {

// Appends every `point_skip`-th valid point of `frame` whose SCS x lies in [x_min, x_max) to
// `out` (cleared first). Never allocates: points beyond out.capacity() are counted as dropped.
void TransformToScs(const Frame& frame, const PipePose& pose, int point_skip, double x_min,
                    double x_max, ScsCloud& out);

}  // namespace etde
