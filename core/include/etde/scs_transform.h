// Transform of camera points into the SCS with point skipping N_p (§4.1 end, §5).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>

#include "etde/frame.h"
#include "etde/multipath_bias.h"
#include "etde/pipe_pose.h"
#include "etde/point_skip.h"
#include "etde/scs_cloud.h"

namespace etde {

// Appends the points of `frame` that the point skipping N_p = `point_skip` selects (§5, the
// shared pattern of point_skip.h: every a-th row × every b-th column of an organized frame, every
// N_p-th point of an unorganized one), that are valid and whose SCS x lies in [x_min, x_max), to
// `out` (cleared first), in row-major order. Never allocates: points beyond out.capacity() are
// counted as dropped; MakePointSkipPattern(point_skip, frame).count() bounds what can pass.
// With `multipath` (pose.multipath_albedo > 0), each point is first shortened along its ray by
// the one-bounce multipath bias of its axial distance (etde/multipath_bias.h), as the pose fit's
// samples are, so the ETDE band's wall lies on the corrected pipe wall.
void TransformToScs(const Frame& frame, const PipePose& pose, int point_skip, double x_min,
                    double x_max, ScsCloud& out,
                    const StraightPipeMultipathBias* multipath = nullptr);

// The skipped points whose linear coordinate v = row · p (float32) lies in [lo, hi): calls
// f(p, v) for every point p of `frame` (camera frame) that the skipping N_p = `point_skip`
// selects (point_skip.h) with v in range, in row-major order. Invalid points (NaN) never pass.
// The one loop behind ForEachBandPoint (v = X_S) and the bend navigator's elbow-plane slab
// (v = the distance off the elbow plane, bend_navigator.h). Allocation-free.
template <typename F>
void ForEachPointInRowRange(const Frame& frame, int point_skip, const Eigen::Vector3f& row,
                            float lo, float hi, F&& f) {
  const float r0 = row.x(), r1 = row.y(), r2 = row.z();
  // §5: the shared skipping pattern (a lattice of rows × columns on an organized frame).
  const PointSkipPattern pattern = MakePointSkipPattern(point_skip, frame);
  const std::size_t step = pattern.col_stride;
  const std::size_t cols = pattern.cols();
  const PointXYZI* points = frame.points.data();

  // Per selected row, blocks of strided points: first v of the whole block (a branch-free loop
  // the compiler vectorises), then the range test and `f` for the points that pass. Invalid
  // points are NaN, so their v fails the range test without a separate check.
  constexpr std::size_t kBlock = 256;
  alignas(32) std::array<float, kBlock> vs;
  for (std::uint32_t r = 0; r < pattern.height; r += pattern.row_stride) {
    const PointXYZI* line = points + static_cast<std::size_t>(r) * pattern.width;
    for (std::size_t first = 0; first < cols; first += kBlock) {
      const std::size_t m = std::min(kBlock, cols - first);
      const PointXYZI* block = line + first * step;
      for (std::size_t k = 0; k < m; ++k) {
        const PointXYZI& p = block[k * step];
        vs[k] = r0 * p.x + r1 * p.y + r2 * p.z;
      }
      for (std::size_t k = 0; k < m; ++k) {
        if (!(vs[k] >= lo && vs[k] < hi)) continue;
        f(block[k * step], vs[k]);
      }
    }
  }
}

// The one definition of which points a band [x_min, x_max) of SCS x holds (TransformToScs, the
// preview of preview_sampler.h): calls f(p, x_s) for every point p of `frame` (camera frame) that
// the skipping N_p = `point_skip` selects, that is valid and whose SCS x (float32, x_s) lies in
// [x_min, x_max), in row-major order. Allocation-free.
template <typename F>
void ForEachBandPoint(const Frame& frame, const PipePose& pose, int point_skip, double x_min,
                      double x_max, F&& f) {
  const Eigen::Matrix3f r = pose.Rotation().cast<float>();
  ForEachPointInRowRange(frame, point_skip, r.row(0).transpose(), static_cast<float>(x_min),
                         static_cast<float>(x_max), static_cast<F&&>(f));
}

}  // namespace etde
