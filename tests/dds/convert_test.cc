// Core <-> wire conversions are lossless and the sample checks reject what they must.
#include "etde/dds/convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

namespace etde::dds {
namespace {

Frame MakeFrame(std::uint32_t w, std::uint32_t h) {
  Frame f;
  f.width = w;
  f.height = h;
  f.points.resize(static_cast<std::size_t>(w) * h);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    const float v = static_cast<float>(i);
    f.points[i] = {v * 0.001f, -v * 0.002f, v * 0.003f + 0.5f, v};
  }
  f.points[3].x = std::numeric_limits<float>::quiet_NaN();  // an invalid return survives
  f.meta.index = 17;
  f.meta.stamp_ns = 123456789;
  f.meta.has_stamp = true;
  f.meta.odometer_m = 4.25;
  f.meta.gravity = {0.1, 0.0, 0.99498743710662};
  return f;
}

// `out` is MakeFrame(8, 6)'s frame `in` back from the wire: the same points bit for bit, its
// size and metadata.
void ExpectMakeFrameBack(const Frame& in, const Frame& out) {
  ASSERT_EQ(out.points.size(), in.points.size());
  EXPECT_EQ(std::memcmp(out.points.data(), in.points.data(), in.points.size() * 16), 0);
  EXPECT_EQ(out.width, 8u);
  EXPECT_EQ(out.height, 6u);
  EXPECT_EQ(out.meta.index, 17u);
  EXPECT_EQ(out.meta.stamp_ns, 123456789);
  EXPECT_TRUE(out.meta.has_stamp);
  EXPECT_EQ(out.meta.odometer_m, 4.25);
  EXPECT_EQ(out.meta.gravity, in.meta.gravity);
}

TEST(Convert, FrameRoundTripIsBitExact) {
  const Frame in = MakeFrame(8, 6);
  etde_msg_PointCloudFrame msg{};
  FrameToWire(in, "sim", 42, msg);
  EXPECT_EQ(CheckFrame(msg), SampleCheck::kOk);
  EXPECT_EQ(msg.xyzi._length, 4u * 48u);
  EXPECT_FALSE(msg.xyzi._release);  // borrowed, never freed by Cyclone
  Frame out;
  WireToFrame(msg, out);
  ExpectMakeFrameBack(in, out);
}

// The fixed-size shared-memory frame (etde/frame/shm) gives core the same frame, and a header
// claiming more points than its array holds is refused.
TEST(Convert, ShmFrameRoundTripIsBitExactAndBounded) {
  const Frame in = MakeFrame(8, 6);
  ASSERT_TRUE(FitsShmFrame(in));
  auto msg = std::make_unique<etde_msg_PointCloudFrameShm>();
  FrameToShmWire(in, "sim", 42, *msg);
  EXPECT_STREQ(msg->sensor_id, "sim");
  const FrameSampleView view = ViewOf(*msg);
  EXPECT_EQ(view.xyzi_length, 4u * 48u);
  EXPECT_EQ(view.publish_ns, 42);
  EXPECT_EQ(CheckFrame(view), SampleCheck::kOk);
  Frame out;
  WireToFrame(view, out);
  ExpectMakeFrameBack(in, out);

  EXPECT_TRUE(FitsShmFrame(MakeFrame(640, 480)));
  EXPECT_FALSE(FitsShmFrame(MakeFrame(641, 480)));
  msg->width = 641;  // 641 x 480 points: beyond the array
  msg->height = 480;
  EXPECT_EQ(CheckFrame(ViewOf(*msg)), SampleCheck::kCountMismatch);
  msg->width = 0xffffffffu;  // w x h overflowing 32 bits
  msg->height = 0xffffffffu;
  EXPECT_EQ(CheckFrame(ViewOf(*msg)), SampleCheck::kTooLarge);
}

TEST(Convert, MalformedFramesAreRejected) {
  const Frame in = MakeFrame(8, 6);
  etde_msg_PointCloudFrame msg{};
  FrameToWire(in, "sim", 42, msg);
  etde_msg_PointCloudFrame bad = msg;
  bad.width = 9;  // 9 x 6 ≠ 48 points
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kCountMismatch);
  bad = msg;
  bad.xyzi._length -= 1;  // not a whole number of points
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kCountMismatch);
  bad = msg;
  bad.odometer_m = std::nan("");
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kBadMetadata);
  bad = msg;
  bad.gravity = {std::nan(""), 0, 1};
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kBadMetadata);
  bad = msg;
  bad.gravity = {0, 0, 0};
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kBadMetadata);
  bad = msg;
  bad.width = 0;
  bad.height = 0;
  bad.xyzi._length = 0;
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kEmpty);
  bad = msg;
  bad.width = 100000;
  bad.height = 100000;
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kTooLarge);
  bad = msg;
  bad.width = 0xffffffffu;  // width × height overflows 32 bits
  bad.height = 0xffffffffu;
  EXPECT_EQ(CheckFrame(bad), SampleCheck::kTooLarge);
}

TEST(Convert, EstimatesKeepUnknownsUnknown) {
  ElbowEstimate e;
  e.frame_index = 5;
  e.detected = true;
  e.coverage = {3, 1};
  e.theta = 0.25;
  e.distance = 1.5;  // radius and length unknown
  etde_msg_ElbowEstimate msg{};
  ElbowToWire(e, msg);
  EXPECT_TRUE(msg.theta_known);
  EXPECT_FALSE(msg.radius_known);
  EXPECT_FALSE(msg.length_known);
  const ElbowEstimate back = ElbowFromWire(msg);
  EXPECT_EQ(back.theta, e.theta);
  EXPECT_EQ(back.distance, e.distance);
  EXPECT_FALSE(back.radius.has_value());
  EXPECT_FALSE(back.length.has_value());
  EXPECT_EQ(back.coverage.inner_occupied, 3);
  EXPECT_TRUE(back.detected);
}

TEST(Convert, ReportRoundTrip) {
  FrameReport r;
  r.frame_index = 9;
  r.stamp_ns = 77;
  r.odometer_m = 6.5;
  r.pipe_type = PipeType::kTee;
  r.pose.status = PoseStatus::kOk;
  r.pose.pose.d_max = 0.4842;
  r.pose.pose.yaw = -0.01;
  TeeEstimate t;
  t.detected = true;
  t.radius = 0.24;
  r.tee = t;  // elbow path missing
  r.degraded = true;
  r.pose_held = true;
  r.bend.state = BendState::kInside;
  r.bend.arc_m = 0.4;
  r.bend.radius = 0.76;
  etde_msg_FrameReport msg{};
  ReportToWire(r, msg);
  const FrameReport back = ReportFromWire(msg);
  EXPECT_EQ(back.pipe_type, PipeType::kTee);
  EXPECT_FALSE(back.elbow.has_value());
  ASSERT_TRUE(back.tee.has_value());
  EXPECT_EQ(back.tee->radius, 0.24);
  EXPECT_TRUE(back.degraded);
  EXPECT_TRUE(back.pose_held);
  EXPECT_EQ(back.pose.pose.d_max, 0.4842);
  EXPECT_EQ(back.pose.pose.yaw, -0.01);
  EXPECT_EQ(back.bend.state, BendState::kInside);
  EXPECT_EQ(back.bend.arc_m, 0.4);
  EXPECT_EQ(back.bend.radius, 0.76);
  EXPECT_FALSE(back.bend.length);  // unknown stays unknown
  EXPECT_FALSE(back.bend.start_distance_m);
}

TEST(Convert, TracksRoundTripBorrowingTheStorage) {
  FeatureTracks tracks;
  tracks.frame_index = 41;
  tracks.odometer_m = 5.25;
  tracks.count = 2;
  FeatureTrack& a = tracks.tracks[0];
  a.id = 7;
  a.kind = TrackKind::kElbow;
  a.status = TrackStatus::kClosed;
  a.first_seen_odometer_m = 3.5;
  a.last_seen_odometer_m = 5.0;
  a.detections = 12;
  a.theta = {true, -0.25, 0.003, 11, 1};
  a.distance = {true, -1.3, 0.004, 10, 0};
  FeatureTrack& b = tracks.tracks[1];
  b.id = 8;
  b.kind = TrackKind::kTee;
  b.status = TrackStatus::kTentative;
  b.detections = 1;
  b.radius = {true, 0.15, 0.002, 1, 0};
  WireTrackStorage storage{};
  etde_msg_FeatureTracks msg{};
  TracksToWire(tracks, storage, msg);
  EXPECT_EQ(msg.tracks._buffer, storage.data());  // borrowed, not allocated
  EXPECT_FALSE(msg.tracks._release);
  EXPECT_EQ(msg.tracks._length, 2u);
  EXPECT_EQ(msg.tracks._maximum, static_cast<std::uint32_t>(kMaxTracks));
  EXPECT_EQ(msg.tracks._buffer[0].length.known, false);
  EXPECT_EQ(msg.tracks._buffer[0].length.estimate, 0.0);  // unknown: 0 on the wire
  const FeatureTracks back = TracksFromWire(msg);
  EXPECT_EQ(back.frame_index, 41u);
  EXPECT_EQ(back.odometer_m, 5.25);
  ASSERT_EQ(back.count, 2);
  EXPECT_EQ(back.tracks[0].id, 7u);
  EXPECT_EQ(back.tracks[0].kind, TrackKind::kElbow);
  EXPECT_EQ(back.tracks[0].status, TrackStatus::kClosed);
  EXPECT_EQ(back.tracks[0].first_seen_odometer_m, 3.5);
  EXPECT_EQ(back.tracks[0].last_seen_odometer_m, 5.0);
  EXPECT_EQ(back.tracks[0].detections, 12);
  EXPECT_EQ(back.tracks[0].theta.value, -0.25);
  EXPECT_EQ(back.tracks[0].theta.sigma, 0.003);
  EXPECT_EQ(back.tracks[0].theta.fused, 11);
  EXPECT_EQ(back.tracks[0].theta.rejected, 1);
  EXPECT_EQ(back.tracks[0].distance.value, -1.3);
  EXPECT_FALSE(back.tracks[0].radius.known);
  EXPECT_EQ(back.tracks[1].kind, TrackKind::kTee);
  EXPECT_EQ(back.tracks[1].status, TrackStatus::kTentative);
  EXPECT_EQ(back.tracks[1].radius.value, 0.15);
  // A sample claiming more tracks than the bound is cut to kMaxTracks.
  msg.tracks._length = 100;
  EXPECT_EQ(TracksFromWire(msg).count, kMaxTracks);
}

TEST(Convert, WorkItemRoundTrip) {
  ScsCloud cloud(4);
  cloud.Push({1, 2, 3, 4});
  cloud.Push({5, 6, 7, 8});
  WorkItemHeader h;
  h.frame_index = 3;
  h.pose_ok = true;
  h.pipe = {0.48, 0.47, 0.1};
  etde_msg_WorkItemHeader mh{};
  dds_sequence_float seq{};
  WorkItemToWire(h, cloud, 11, mh, seq);
  EXPECT_EQ(CheckWorkItem(mh, seq), SampleCheck::kOk);
  WorkItemHeader h2;
  ScsCloud cloud2;
  WorkItemFromWire(mh, seq, h2, cloud2);
  ASSERT_EQ(cloud2.size(), 2u);
  EXPECT_EQ(cloud2[1].z, 7.0f);
  EXPECT_EQ(h2.pipe.d_min, 0.47);
  EXPECT_TRUE(h2.pose_ok);
  seq._length = 7;
  EXPECT_EQ(CheckWorkItem(mh, seq), SampleCheck::kCountMismatch);
}

}  // namespace
}  // namespace etde::dds
