// Faults: EDE killed mid-run (ETDE keeps reporting, degraded; health shows it within one
// deadline; complete again within 1 s of EDE's restart), and malformed samples (rejected,
// counted in health, nothing crashes).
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

TEST(DdsFaults, KilledElbowDegradesThenRecovers) {
  TestDomain domain("DdsFaults.KilledElbowDegradesThenRecovers");
  const std::string dir = TempDir("dds_kill");
  Observer observer(domain.domain, kPeriod);
  ProcessGroup procs;
  procs.Start("etde-pose", {}, dir + "/pose.log");
  pid_t elbow = procs.Start("etde-elbow", {}, dir + "/elbow.log");
  procs.Start("etde-tee", {}, dir + "/tee.log");
  ASSERT_TRUE(observer.PumpUntil(
      [&] { return observer.LatestHealth("pose") && observer.LatestHealth("elbow"); }, 20.0));
  observer.Pump(1.0);
  // The live simulator, small frames, looping the approach to the elbow.
  procs.Start("etde-camera",
              {"--scenario", SourceDir() + "/config/scenarios/prototype.yaml", "--from", "4.0",
               "--to", "6.0", "--loop", "--scenario-set", "camera.width=160", "--scenario-set",
               "camera.height=120"},
              dir + "/camera.log");

  auto complete_after = [&](std::int64_t t) {
    int n = 0;
    for (const auto& r : observer.reports) n += r.received_mono_ns > t && !r.report.degraded;
    return n;
  };
  ASSERT_TRUE(observer.PumpUntil([&] { return complete_after(0) >= 10; }, 20.0))
      << "no complete reports; logs in " << dir;

  // Kill EDE.
  const std::int64_t t_kill = Observer::Now();
  const std::size_t health_before = observer.health.size();
  procs.Kill(elbow, SIGKILL);
  ASSERT_EQ(procs.Wait(elbow, 5.0), 128 + SIGKILL);
  observer.Pump(2.0);

  // ETDE kept publishing, and every report after the first period carries no elbow result.
  std::size_t after = 0, degraded = 0;
  for (const auto& r : observer.reports) {
    if (r.received_mono_ns <= t_kill + static_cast<std::int64_t>(2 * kPeriod * 1e9)) continue;
    ++after;
    degraded += r.report.degraded && !r.report.elbow && r.report.tee;
  }
  EXPECT_GE(after, 10u) << "ETDE stopped publishing without EDE";
  EXPECT_EQ(degraded, after) << "reports after the kill must be degraded, tee only";

  // Health shows the loss within one deadline of the estimates topic.
  const double deadline_s = DeadlineSeconds(Topic::kElbowEstimate, kPeriod);
  std::int64_t t_health = 0;
  for (std::size_t i = health_before; i < observer.health.size(); ++i) {
    const auto& h = observer.health[i];
    if (std::string(h.health.component) == "pose" && h.health.state == etde_msg_STATE_DEGRADED) {
      t_health = h.received_mono_ns;
      break;
    }
  }
  ASSERT_NE(t_health, 0) << "pose never reported DEGRADED";
  EXPECT_LE(static_cast<double>(t_health - t_kill) * 1e-9, deadline_s)
      << "health showed the loss " << (t_health - t_kill) * 1e-6 << " ms after the kill";
  std::printf("health DEGRADED %.0f ms after the kill (deadline %.0f ms)\n",
              static_cast<double>(t_health - t_kill) * 1e-6, deadline_s * 1e3);
  const etde_msg_Health* pose = observer.LatestHealth("pose");
  ASSERT_NE(pose, nullptr);
  EXPECT_GT(pose->degraded_reports, 0u);

  // Restart EDE: complete reports again within 1 s of it coming up.
  const std::int64_t t_restart = Observer::Now();
  elbow = procs.Start("etde-elbow", {}, dir + "/elbow2.log");
  ASSERT_TRUE(observer.PumpUntil([&] { return complete_after(t_restart) >= 1; }, 10.0))
      << "reports never complete again; logs in " << dir;
  std::int64_t t_complete = 0;
  for (const auto& r : observer.reports) {
    if (r.received_mono_ns > t_restart && !r.report.degraded) {
      t_complete = r.received_mono_ns;
      break;
    }
  }
  // EDE is "up" when its participant announces itself (its first health sample). That sample
  // can be taken after the first complete report, so pump until it is here too.
  const auto elbow_health_after_restart = [&] {
    for (const auto& h : observer.health)
      if (h.received_mono_ns > t_restart && std::string(h.health.component) == "elbow") return true;
    return false;
  };
  observer.PumpUntil(elbow_health_after_restart, 3.0);
  std::int64_t t_up = 0;
  for (const auto& h : observer.health) {
    if (h.received_mono_ns > t_restart && std::string(h.health.component) == "elbow") {
      t_up = h.received_mono_ns;
      break;
    }
  }
  ASSERT_NE(t_up, 0);
  EXPECT_LE(static_cast<double>(t_complete - t_up) * 1e-9, 1.0)
      << "complete " << (t_complete - t_up) * 1e-6 << " ms after EDE came up ("
      << (t_complete - t_restart) * 1e-6 << " ms after its start)";
  std::printf("complete again %.0f ms after EDE came up, %.0f ms after its start\n",
              static_cast<double>(t_complete - t_up) * 1e-6,
              static_cast<double>(t_complete - t_restart) * 1e-6);
  observer.Pump(0.5);
  EXPECT_FALSE(observer.reports.back().report.degraded);
}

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
