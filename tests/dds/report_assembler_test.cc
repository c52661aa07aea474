// The Fig. 14 coordination rule (report_assembler.h): complete reports leave at once and in
// frame order; a result missing when the next frame's work goes out makes the report degraded;
// a result after that is late.
#include "etde/dds/report_assembler.h"

#include <gtest/gtest.h>

namespace etde::dds {
namespace {

FrameMeta Meta(std::uint64_t k) {
  FrameMeta m;
  m.index = k;
  m.odometer_m = 0.1 * static_cast<double>(k);
  return m;
}

ElbowEstimate Elbow(std::uint64_t k, bool detected) {
  ElbowEstimate e;
  e.frame_index = k;
  e.detected = detected;
  if (detected) e.theta = 0.5;
  return e;
}

TeeEstimate Tee(std::uint64_t k, bool detected) {
  TeeEstimate t;
  t.frame_index = k;
  t.detected = detected;
  return t;
}

TEST(ReportAssembler, CompleteReportLeavesAtOnceWithItsClass) {
  ReportAssembler a;
  PoseResult pose;
  pose.status = PoseStatus::kOk;
  a.Open(Meta(0), pose, /*pose_held=*/false, BendReport{}, true, 11, 0);
  EXPECT_FALSE(a.Pop());
  EXPECT_TRUE(a.AddTee(Tee(0, true)));
  EXPECT_FALSE(a.Pop());  // still waiting for EDE
  EXPECT_TRUE(a.AddElbow(Elbow(0, true)));
  const auto r = a.Pop();
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->report.degraded);
  EXPECT_EQ(r->report.pipe_type, PipeType::kElbow);  // §4.2: the elbow takes precedence
  EXPECT_EQ(r->publish_ns, 11);
  EXPECT_EQ(r->report.odometer_m, 0.0);
  EXPECT_EQ(a.open_count(), 0u);
}

TEST(ReportAssembler, MissingResultIsDeclaredAtTheNextFrameAndLateAfterwards) {
  ReportAssembler a;
  const PoseResult pose;
  a.Open(Meta(1), pose, /*pose_held=*/true, BendReport{}, true, 0, 0);
  EXPECT_TRUE(a.AddTee(Tee(1, true)));
  EXPECT_FALSE(a.Pop());
  a.ExpireBefore(2);  // frame 2's work is about to go out
  const auto r = a.Pop();
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->report.degraded);
  EXPECT_TRUE(r->report.pose_held);  // carried from Open
  EXPECT_TRUE(r->elbow_missing);
  EXPECT_FALSE(r->tee_missing);
  EXPECT_EQ(r->report.pipe_type, PipeType::kTee);  // classified from what arrived
  EXPECT_FALSE(a.AddElbow(Elbow(1, false)));       // late
}

TEST(ReportAssembler, ReportsLeaveInFrameOrder) {
  ReportAssembler a;
  const PoseResult pose;
  a.Open(Meta(2), pose, /*pose_held=*/false, BendReport{}, true, 0, 0);
  a.Open(Meta(3), pose, /*pose_held=*/false, BendReport{}, true, 0, 0);
  EXPECT_TRUE(a.AddElbow(Elbow(3, false)));
  EXPECT_TRUE(a.AddTee(Tee(3, false)));
  EXPECT_FALSE(a.Pop());  // 3 is complete but 2 is not resolved yet
  EXPECT_TRUE(a.AddElbow(Elbow(2, false)));
  EXPECT_TRUE(a.AddTee(Tee(2, false)));
  auto r = a.Pop();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->report.frame_index, 2u);
  r = a.Pop();
  ASSERT_TRUE(r);
  EXPECT_EQ(r->report.frame_index, 3u);
  EXPECT_EQ(r->report.pipe_type, PipeType::kStraight);
}

TEST(ReportAssembler, NoNextFrameExpiresByTime) {
  ReportAssembler a;
  a.Open(Meta(4), PoseResult{}, /*pose_held=*/false, BendReport{}, true, 0, 1000);
  a.ExpireOpenedBefore(1000);  // opened at 1000: not before
  EXPECT_FALSE(a.Pop());
  a.ExpireOpenedBefore(1001);
  const auto r = a.Pop();
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->elbow_missing && r->tee_missing);
}

TEST(ReportAssembler, UnknownFrameResultIsRefused) {
  ReportAssembler a;
  EXPECT_FALSE(a.AddElbow(Elbow(9, true)));
  EXPECT_FALSE(a.AddTee(Tee(9, true)));
}

}  // namespace
}  // namespace etde::dds
