// Faults: malformed samples (rejected, counted in health, nothing crashes). A component killed
// mid-run (EDE and every other) is tests/resilience/kill_test.cc.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/qos.h"
#include "harness.h"

namespace etde::dds::test {
namespace {

constexpr double kPeriod = 0.1;  // config/etde.yaml camera.rate_hz = 10

TEST(DdsFaults, MalformedSamplesAreRejectedAndCounted) {
  TestDomain domain("DdsFaults.MalformedSamplesAreRejectedAndCounted");
  const std::string dir = TempDir("dds_malformed");
  Observer observer(domain.domain, kPeriod);
  ProcessGroup procs;
  const pid_t pose = procs.Start("etde-pose", {}, dir + "/pose.log");
  const pid_t elbow = procs.Start("etde-elbow", {}, dir + "/elbow.log");
  ASSERT_TRUE(observer.PumpUntil(
      [&] { return observer.LatestHealth("pose") && observer.LatestHealth("elbow"); }, 20.0));

  const dds_entity_t frames = observer.participant().CreateWriter(Topic::kFrame);
  const dds_entity_t work = observer.participant().CreateWriter(Topic::kElbowWork);
  ASSERT_TRUE(WaitForReaders(frames, 1, 10.0));
  ASSERT_TRUE(WaitForReaders(work, 1, 10.0));
  ASSERT_TRUE(observer.WaitForReportWriters(1, 10.0)) << "pose's reports never matched";
  // The writer side sees a match before the reader side has discovered the writer; a volatile
  // sample written in between is not delivered. Let both sides settle (as the equality test).
  observer.Pump(1.0);

  Frame good;
  good.width = 16;
  good.height = 12;
  good.points.assign(16 * 12, PointXYZI{1.0f, 0.1f, 0.1f, 5.0f});
  etde_msg_PointCloudFrame msg{};
  std::uint64_t index = 0;
  auto send = [&](auto mutate) {
    good.meta.index = index++;
    FrameToWire(good, "test", RealtimeNs(), msg);
    mutate(msg);
    ASSERT_EQ(dds_write(frames, &msg), 0);
    observer.Pump(0.05);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  send([](auto&) {});                            // valid
  send([](auto& m) { m.width = 17; });           // count ≠ width × height
  send([&](auto& m) { m.odometer_m = nan; });    // NaN metadata
  send([&](auto& m) { m.gravity.z = nan; });     // NaN gravity
  send([](auto& m) { m.gravity = {0, 0, 0}; });  // no gravity
  send([](auto& m) {
    m.width = m.height = 0;
    m.xyzi._length = 0;
  });  // empty
  send([](auto& m) {
    m.width = 1u << 20;
    m.height = 1u << 20;
  });  // absurd size
  send([](auto& m) {
    m.width = 0xffffffffu;
    m.height = 2;
  });                  // overflowing size
  send([](auto&) {});  // valid again
  constexpr std::uint64_t kBadFrames = 7;

  etde_msg_ElbowWorkItem item{};
  std::vector<float> xyzi(4 * 10, 0.5f);
  item.header.pose_ok = true;
  item.header.pipe = {0.48, 0.48, 0.0};
  item.xyzi = {static_cast<std::uint32_t>(xyzi.size()), static_cast<std::uint32_t>(xyzi.size()),
               xyzi.data(), false};
  item.xyzi._length = 4 * 10 - 1;  // not whole points
  ASSERT_EQ(dds_write(work, &item), 0);
  item.xyzi._length = 4 * 10;
  item.header.pipe.d_max = nan;  // NaN pipe model
  ASSERT_EQ(dds_write(work, &item), 0);
  constexpr std::uint64_t kBadItems = 2;

  ASSERT_TRUE(observer.PumpUntil(
      [&] {
        const etde_msg_Health* p = observer.LatestHealth("pose");
        const etde_msg_Health* e = observer.LatestHealth("elbow");
        return p && e && p->rejected >= kBadFrames && e->rejected >= kBadItems;
      },
      5.0))
      << "rejections not counted in health; logs in " << dir;
  EXPECT_EQ(observer.LatestHealth("pose")->rejected, kBadFrames);
  EXPECT_EQ(observer.LatestHealth("elbow")->rejected, kBadItems);
  // The two valid frames were processed and reported (degraded: no TDE in this test).
  ASSERT_TRUE(observer.PumpUntil([&] { return observer.reports.size() >= 2; }, 5.0))
      << observer.reports.size() << " report(s) arrived"
      << (observer.reports.empty()
              ? std::string()
              : ", first for frame " + std::to_string(observer.reports[0].report.frame_index))
      << "; logs in " << dir;
  EXPECT_EQ(observer.reports[0].report.frame_index, 0u);
  EXPECT_EQ(observer.reports[1].report.frame_index, 8u);
  EXPECT_TRUE(procs.Running(pose));
  EXPECT_TRUE(procs.Running(elbow));
}

}  // namespace
}  // namespace etde::dds::test
