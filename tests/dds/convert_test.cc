// Core <-> wire conversions are lossless and the sample checks reject what they must.
#include "etde/dds/convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

TEST(Convert, FrameRoundTripIsBitExact) {
  const Frame in = MakeFrame(8, 6);
  etde_msg_PointCloudFrame msg{};
  FrameToWire(in, "sim", 42, msg);
  EXPECT_EQ(CheckFrame(msg), SampleCheck::kOk);
  EXPECT_EQ(msg.xyzi._length, 4u * 48u);
  EXPECT_FALSE(msg.xyzi._release);  // borrowed, never freed by Cyclone
  Frame out;
  WireToFrame(msg, out);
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
