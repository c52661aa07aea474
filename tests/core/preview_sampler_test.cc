// PreviewSampler (preview_sampler.h): at most 1 Hz of frame time, at most max_points points (one
// sample ≤ 50 kB on the wire), a subset of the ETDE band's points in the camera frame, the same
// samples for the same frames.
#include "etde/preview_sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

#include "support/alloc_counter.h"
#include "support/pipe_raycast.h"

namespace etde {
namespace {

PipePose TiltedPose() {
  PipePose pose;
  pose.d_max = 0.31;
  pose.d_min = 0.30;
  pose.roll = DegToRad(20.0);
  pose.pitch = DegToRad(-1.0);
  pose.yaw = DegToRad(1.5);
  pose.dy = 0.02;
  pose.dz = -0.015;
  return pose;
}

PoseResult Trusted(const PipePose& pose) {
  PoseResult r;
  r.status = PoseStatus::kOk;
  r.pose = pose;
  return r;
}

// A full 640 × 480 frame of a straight pipe, the camera at `pose`.
Frame RenderFrame(const Params& p, const PipePose& pose, std::uint64_t seed) {
  Frame frame;
  test::RenderStraightPipe(p.camera, pose, test::RaycastNoise::Default(), seed, frame);
  return frame;
}

bool SameBits(const PointXYZI& a, const PointXYZI& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(PreviewSampler, AtMostOncePerSecondOfFrameTime) {
  Params p;
  const PipePose pose = TiltedPose();
  Frame frame = RenderFrame(p, pose, 1);
  PreviewSampler sampler(p);
  PreviewCloud out;
  // 30 Hz stamps (33.333 ms apart, not a divisor of 1 s) starting at an arbitrary epoch.
  const std::int64_t t0 = 1700000000123456789;
  std::vector<std::int64_t> sampled;
  std::vector<std::int64_t> all;
  for (std::uint64_t k = 0; k < 200; ++k) {
    frame.meta.index = k;
    frame.meta.has_stamp = true;
    frame.meta.stamp_ns = t0 + static_cast<std::int64_t>(k) * 33333333;
    all.push_back(frame.meta.stamp_ns);
    if (sampler.Sample(frame, Trusted(pose), p.bands.etde_near_m, out)) {
      EXPECT_EQ(out.frame_index, k);
      sampled.push_back(frame.meta.stamp_ns);
    }
  }
  // Independent expectation: the first frame, then each first frame ≥ 1 s after the last sample.
  std::vector<std::int64_t> expected;
  for (std::int64_t t : all)
    if (expected.empty() || t - expected.back() >= 1000000000) expected.push_back(t);
  EXPECT_EQ(sampled, expected);
  EXPECT_EQ(sampled.size(), 7u);  // 200 frames = 6.63 s: t = 0, 1.0 (frame 30 + 1), ...
  for (std::size_t i = 1; i < sampled.size(); ++i)
    EXPECT_GE(sampled[i] - sampled[i - 1], 1000000000);
}

TEST(PreviewSampler, WithoutStampsUsesFrameIndexTimesPeriodAndRestartsWhenTimeGoesBack) {
  Params p;
  p.camera.rate_hz = 10.0;
  const PipePose pose = TiltedPose();
  Frame frame = RenderFrame(p, pose, 2);
  frame.meta.has_stamp = false;
  frame.meta.stamp_ns = 0;
  PreviewSampler sampler(p);
  PreviewCloud out;
  std::vector<std::uint64_t> sampled;
  for (std::uint64_t k : {0, 1, 5, 9, 10, 11, 19, 20, 3, 4, 13}) {
    frame.meta.index = k;
    if (sampler.Sample(frame, Trusted(pose), p.bands.etde_near_m, out)) sampled.push_back(k);
  }
  // 10 Hz: one per 10 frame indices; index 3 after 20 is a restart (time went back), 13 is 1 s
  // after it.
  EXPECT_EQ(sampled, (std::vector<std::uint64_t>{0, 10, 20, 3, 13}));
}

TEST(PreviewSampler, UntrustedPoseGivesNoPreviewAndKeepsTheSlot) {
  Params p;
  const PipePose pose = TiltedPose();
  Frame frame = RenderFrame(p, pose, 3);
  frame.meta.has_stamp = true;
  PreviewSampler sampler(p);
  PreviewCloud out;
  PoseResult failed = Trusted(pose);
  failed.status = PoseStatus::kNoConvergence;
  frame.meta.stamp_ns = 0;
  EXPECT_FALSE(sampler.Sample(frame, failed, p.bands.etde_near_m, out));
  EXPECT_TRUE(out.points.empty());
  frame.meta.stamp_ns = 100000000;  // 0.1 s later, trusted: the first sample is still due
  EXPECT_TRUE(sampler.Sample(frame, Trusted(pose), p.bands.etde_near_m, out));
}

TEST(PreviewSampler, AtMostMaxPointsSpreadOverTheBandAndASubsetOfItsPoints) {
  Params p;
  p.point_skip = 2;  // every 2nd row, every column (point_skip.h): more band points than 3000
  const PipePose pose = TiltedPose();
  Frame frame = RenderFrame(p, pose, 4);
  frame.meta.index = 7;
  frame.meta.has_stamp = true;
  frame.meta.stamp_ns = 42;
  frame.meta.odometer_m = 3.25;
  PreviewSampler sampler(p);
  PreviewCloud out;
  const double near = 0.9;  // a band following an elbow (PoseRangeDecision::etde_near_m)
  ASSERT_TRUE(sampler.Sample(frame, Trusted(pose), near, out));
  EXPECT_EQ(out.frame_index, 7u);
  EXPECT_EQ(out.stamp_ns, 42);
  EXPECT_TRUE(out.has_stamp);
  EXPECT_DOUBLE_EQ(out.odometer_m, 3.25);
  EXPECT_DOUBLE_EQ(out.band_near_m, near);
  EXPECT_DOUBLE_EQ(out.band_far_m, p.bands.etde_far_m);

  // Independent expectation: the band's points by hand (double precision, so a point on the
  // band's edge may differ from the float32 test: within 2).
  const Eigen::Matrix3d rot = pose.Rotation();
  std::vector<std::size_t> band;  // indices into frame.points
  for (std::size_t i = 0; i < frame.size(); ++i) {
    if ((i / frame.width) % 2 != 0) continue;
    const PointXYZI& c = frame.points[i];
    if (!c.valid()) continue;
    const double xs = rot.row(0).dot(Eigen::Vector3d(c.x, c.y, c.z));
    if (xs >= near && xs < p.bands.etde_far_m) band.push_back(i);
  }
  ASSERT_GT(band.size(), 2u * 3000u);  // the bound matters on this frame
  EXPECT_NEAR(static_cast<double>(out.band_points), static_cast<double>(band.size()), 2.0);
  const std::size_t stride = (out.band_points + 2999) / 3000;
  EXPECT_EQ(out.stride, stride);
  EXPECT_LE(out.points.size(), 3000u);
  EXPECT_EQ(out.points.size(), (out.band_points + stride - 1) / stride);
  // ≤ 50 kB on the wire: 16 B per point plus the header (IDL PreviewCloud, < 100 B).
  EXPECT_LE(out.points.size() * sizeof(PointXYZI) + 100, 50000u);

  // Every preview point is, bit for bit, a band point, in row-major order, and the preview
  // spreads over the band: its first point is the band's first, its last lies in the band's
  // last stride.
  std::size_t next = 0;
  for (const PointXYZI& q : out.points) {
    while (next < frame.size() && !SameBits(frame.points[next], q)) ++next;
    ASSERT_LT(next, frame.size()) << "a preview point that is not a frame point (in order)";
    EXPECT_EQ((next / frame.width) % 2, 0u);
    const double xs = rot.row(0).dot(Eigen::Vector3d(q.x, q.y, q.z));
    EXPECT_GE(xs, near - 1e-5);
    EXPECT_LT(xs, p.bands.etde_far_m + 1e-5);
    ++next;
  }
  EXPECT_TRUE(SameBits(out.points.front(), frame.points[band.front()]));
  const std::size_t last_pos =
      static_cast<std::size_t>(std::find(band.begin(), band.end(), next - 1) - band.begin());
  EXPECT_GE(last_pos + stride + 2, band.size());
}

TEST(PreviewSampler, SmallBandIsSentWhole) {
  Params p;
  const PipePose pose = TiltedPose();
  Frame frame = RenderFrame(p, pose, 5);
  PreviewSampler sampler(p, PreviewLimits{1000000, 1000000000});
  PreviewCloud out;
  ASSERT_TRUE(sampler.Sample(frame, Trusted(pose), p.bands.etde_near_m, out));
  EXPECT_EQ(out.stride, 1u);
  EXPECT_EQ(out.points.size(), out.band_points);
}

TEST(PreviewSampler, DeterministicAndAllocationFreeAfterTheFirstSample) {
  Params p;
  const PipePose pose = TiltedPose();
  PreviewSampler a(p), b(p);
  PreviewCloud out_a, out_b;
  Frame frame = RenderFrame(p, pose, 6);
  frame.meta.has_stamp = true;
  std::size_t samples = 0;
  std::uint64_t allocations = 0;
  for (std::uint64_t k = 0; k < 40; ++k) {
    frame.meta.index = k;
    frame.meta.stamp_ns = static_cast<std::int64_t>(k) * 250000000;  // 4 Hz: every 4th is due
    const PoseResult trusted = Trusted(pose);
    bool got_a = false;
    {
      test::ScopedAllocationCount count;
      got_a = a.Sample(frame, trusted, p.bands.etde_near_m, out_a);
      if (k > 0) allocations += count.count();
    }
    const bool got_b = b.Sample(frame, trusted, p.bands.etde_near_m, out_b);
    ASSERT_EQ(got_a, got_b);
    if (!got_a) continue;
    ++samples;
    EXPECT_EQ(out_a.frame_index, out_b.frame_index);
    EXPECT_EQ(out_a.band_points, out_b.band_points);
    ASSERT_EQ(out_a.points.size(), out_b.points.size());
    EXPECT_EQ(std::memcmp(out_a.points.data(), out_b.points.data(),
                          out_a.points.size() * sizeof(PointXYZI)),
              0);
  }
  EXPECT_EQ(samples, 10u);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace etde
