// Transform of camera points into the SCS with point skipping N_p (§4.1 end, §5).
#pragma once

#include <cstddef>

#include "etde/frame.h"
#include "etde/pipe_pose.h"
#include "etde/scs_cloud.h"

namespace etde {

// Appends the points of `frame` that the point skipping N_p = `point_skip` selects (§5, the
// shared pattern of point_skip.h: every a-th row × every b-th column of an organized frame, every
// N_p-th point of an unorganized one), that are valid and whose SCS x lies in [x_min, x_max), to
// `out` (cleared first), in row-major order. Never allocates: points beyond out.capacity() are
// counted as dropped; MakePointSkipPattern(point_skip, frame).count() bounds what can pass.
void TransformToScs(const Frame& frame, const PipePose& pose, int point_skip, double x_min,
                    double x_max, ScsCloud& out);

}  // namespace etde
