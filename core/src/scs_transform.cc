#include "etde/scs_transform.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>

#include "etde/point_skip.h"

namespace etde {

void TransformToScs(const Frame& frame, const PipePose& pose, int point_skip, double x_min,
                    double x_max, ScsCloud& out) {
  out.Clear();
  const Eigen::Matrix3f r = pose.Rotation().cast<float>();
  const float r00 = r(0, 0), r01 = r(0, 1), r02 = r(0, 2);
  const float r10 = r(1, 0), r11 = r(1, 1), r12 = r(1, 2);
  const float r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  const float dy = static_cast<float>(pose.dy), dz = static_cast<float>(pose.dz);
  const float lo = static_cast<float>(x_min), hi = static_cast<float>(x_max);
  // §5: the shared skipping pattern (a lattice of rows × columns on an organized frame).
  const PointSkipPattern pattern = MakePointSkipPattern(point_skip, frame);
  const std::size_t step = pattern.col_stride;
  const std::size_t cols = pattern.cols();
  const PointXYZI* points = frame.points.data();

  // Per selected row, blocks of strided points: first X_S of the whole block (a branch-free loop
  // the compiler vectorises), then the band test and the full transform of the points that pass.
  // Invalid points are NaN, so their X_S fails the band test without a separate check.
  constexpr std::size_t kBlock = 256;
  alignas(32) std::array<float, kBlock> xs;
  for (std::uint32_t row = 0; row < pattern.height; row += pattern.row_stride) {
    const PointXYZI* line = points + static_cast<std::size_t>(row) * pattern.width;
    for (std::size_t first = 0; first < cols; first += kBlock) {
      const std::size_t m = std::min(kBlock, cols - first);
      const PointXYZI* block = line + first * step;
      for (std::size_t k = 0; k < m; ++k) {
        const PointXYZI& p = block[k * step];
        xs[k] = r00 * p.x + r01 * p.y + r02 * p.z;
      }
      for (std::size_t k = 0; k < m; ++k) {
        if (!(xs[k] >= lo && xs[k] < hi)) continue;
        const PointXYZI& p = block[k * step];
        out.Push({xs[k], r10 * p.x + r11 * p.y + r12 * p.z + dy,
                  r20 * p.x + r21 * p.y + r22 * p.z + dz, p.intensity});
      }
    }
  }
}

}  // namespace etde
