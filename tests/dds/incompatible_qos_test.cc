// A reader that requests more than an etde writer offers (here: transient-local reports, which
// etde-pose offers volatile) is refused by that writer, and etde-pose's health says so, naming
// the policy, within one second (OFFERED_INCOMPATIBLE_QOS; the requested side, a writer that
// offers less than etde-pose's reader requests, is tests/interop's Fast DDS writer).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "etde/dds/clock.h"
#include "etde/dds/qos.h"
#include "harness.h"

namespace etde::dds::test {
namespace {

constexpr double kPeriod = 0.1;  // config/etde.yaml camera.rate_hz = 10

TEST(DdsIncompatibleQos, ReaderRequestingDurableReportsIsRefusedAndShownInHealth) {
  TestDomain domain("DdsIncompatibleQos.ReaderRequestingDurableReportsIsRefusedAndShownInHealth");
  const std::string dir = TempDir("dds_incompatible_qos");
  Observer observer(domain.domain, kPeriod);
  ProcessGroup procs;
  procs.Start("etde-pose", {}, dir + "/pose.log");
  ASSERT_TRUE(observer.PumpUntil([&] { return observer.LatestHealth("pose") != nullptr; }, 20.0))
      << "pose did not come up; see " << dir;
  ASSERT_TRUE(observer.WaitForReportWriters(1, 10.0));
  const std::size_t health_before = observer.health.size();

  dds_qos_t* qos = MakeQos(Topic::kReport, kPeriod);
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  const std::int64_t t_created_ns = RealtimeNs();
  const dds_entity_t reader =
      dds_create_reader(observer.participant().handle(),
                        observer.participant().TopicOf(Topic::kReport), qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(reader, 0);

  const auto refused = [&]() -> const etde_msg_Health* {
    for (std::size_t i = health_before; i < observer.health.size(); ++i) {
      const etde_msg_Health& h = observer.health[i].health;
      if (std::string(h.component) == "pose" && h.offered_incompatible_qos > 0) return &h;
    }
    return nullptr;
  };
  ASSERT_TRUE(observer.PumpUntil([&] { return refused() != nullptr; }, 5.0))
      << "pose's health never counted the refused reader; see " << dir;
  const etde_msg_Health& h = *refused();
  const double after_s = static_cast<double>(h.stamp_ns - t_created_ns) * 1e-9;
  EXPECT_LE(after_s, 1.0);
  EXPECT_EQ(h.offered_incompatible_qos, 1u);
  EXPECT_EQ(h.requested_incompatible_qos, 0u);
  EXPECT_EQ(h.last_incompatible_policy, DDS_DURABILITY_QOS_POLICY_ID);
  EXPECT_EQ(h.state, etde_msg_STATE_DEGRADED);
  EXPECT_NE(
      std::string(h.detail).find("etde/report writer refused a reader: incompatible DURABILITY"),
      std::string::npos)
      << h.detail;
  // The refused reader really is unmatched.
  dds_subscription_matched_status_t st;
  ASSERT_EQ(dds_get_subscription_matched_status(reader, &st), 0);
  EXPECT_EQ(st.current_count, 0u);
  std::printf(
      "reader requesting transient-local reports refused for %s: in pose's health %.0f ms "
      "after its creation\n",
      std::string(QosPolicyName(h.last_incompatible_policy)).c_str(), after_s * 1e3);
}

}  // namespace
}  // namespace etde::dds::test
