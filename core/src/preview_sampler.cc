#include "etde/preview_sampler.h"

#include <algorithm>

#include "etde/scs_transform.h"

namespace etde {

PreviewSampler::PreviewSampler(const Params& params, PreviewLimits limits)
    : point_skip_(params.point_skip),
      etde_far_m_(params.bands.etde_far_m),
      period_ns_(params.camera.rate_hz > 0 ? 1e9 / params.camera.rate_hz : 0.0),
      limits_(limits) {
  limits_.max_points = std::max<std::size_t>(limits_.max_points, 1);
}

std::int64_t PreviewSampler::FrameTimeNs(const FrameMeta& meta) const {
  if (meta.has_stamp) return meta.stamp_ns;
  return static_cast<std::int64_t>(static_cast<double>(meta.index) * period_ns_);
}

bool PreviewSampler::Sample(const Frame& frame, const PoseResult& pose, double etde_near_m,
                            PreviewCloud& out) {
  if (!pose.ok()) return false;
  const std::int64_t t = FrameTimeNs(frame.meta);
  if (has_last_ && t >= last_ns_ && t - last_ns_ < limits_.min_interval_ns) return false;
  has_last_ = true;
  last_ns_ = t;

  std::size_t band = 0;
  ForEachBandPoint(frame, pose.pose, point_skip_, etde_near_m, etde_far_m_,
                   [&](const PointXYZI&, float) { ++band; });
  const std::size_t max = limits_.max_points;
  const std::size_t stride = std::max<std::size_t>(1, (band + max - 1) / max);
  out.points.clear();
  out.points.reserve(max);  // allocates on the first sample into `out` only
  std::size_t i = 0;
  ForEachBandPoint(frame, pose.pose, point_skip_, etde_near_m, etde_far_m_,
                   [&](const PointXYZI& p, float) {
                     if (i++ % stride == 0) out.points.push_back(p);  // ceil(band/stride) <= max
                   });
  out.frame_index = frame.meta.index;
  out.stamp_ns = frame.meta.stamp_ns;
  out.has_stamp = frame.meta.has_stamp;
  out.odometer_m = frame.meta.odometer_m;
  out.band_near_m = etde_near_m;
  out.band_far_m = etde_far_m_;
  out.band_points = static_cast<std::uint32_t>(band);
  out.stride = static_cast<std::uint32_t>(stride);
  return true;
}

}  // namespace etde
