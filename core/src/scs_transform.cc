#include "etde/scs_transform.h"

#include <cmath>

namespace etde {

void TransformToScs(const Frame& frame, const PipePose& pose, int point_skip, double x_min,
                    double x_max, ScsCloud& out, const StraightPipeMultipathBias* multipath) {
  out.Clear();
  const Eigen::Matrix3f r = pose.Rotation().cast<float>();
  const float r10 = r(1, 0), r11 = r(1, 1), r12 = r(1, 2);
  const float r20 = r(2, 0), r21 = r(2, 1), r22 = r(2, 2);
  const float dy = static_cast<float>(pose.dy), dz = static_cast<float>(pose.dz);
  if (multipath != nullptr) {
    ForEachBandPoint(frame, pose, point_skip, x_min, x_max, [&](const PointXYZI& p, float x_s) {
      const float range = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
      const float s = 1.0f - static_cast<float>(multipath->AxialBias(x_s)) / range;
      out.Push({s * x_s, s * (r10 * p.x + r11 * p.y + r12 * p.z) + dy,
                s * (r20 * p.x + r21 * p.y + r22 * p.z) + dz, p.intensity});
    });
    return;
  }
  ForEachBandPoint(frame, pose, point_skip, x_min, x_max, [&](const PointXYZI& p, float x_s) {
    out.Push({x_s, r10 * p.x + r11 * p.y + r12 * p.z + dy, r20 * p.x + r21 * p.y + r22 * p.z + dz,
              p.intensity});
  });
}

}  // namespace etde
