// The whole multi-process pipeline (camera replaying an etde-sim recording -> etde-pose ->
// etde-elbow + etde-tee -> reports) gives the same numbers as etde-offline on the same frames.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "etde/offline/report_json.h"
#include "harness.h"

namespace etde::dds::test {
namespace {

// Runs `command` (stderr to `log`) and returns its stdout lines.
std::vector<std::string> RunAndCapture(const std::string& command, const std::string& log,
                                       int* exit_code) {
  std::vector<std::string> lines;
  FILE* p = popen((command + " 2>" + log).c_str(), "r");
  if (p == nullptr) return lines;
  char buf[1 << 16];
  std::string line;
  while (std::fgets(buf, sizeof buf, p) != nullptr) {
    line += buf;
    if (!line.empty() && line.back() == '\n') {
      line.pop_back();
      lines.push_back(line);
      line.clear();
    }
  }
  *exit_code = pclose(p);
  return lines;
}

TEST(DdsPipeline, FusedReportsEqualOfflineRunner) {
  TestDomain domain("DdsPipeline.FusedReportsEqualOfflineRunner");
  const std::string dir = TempDir("dds_equality");
  const std::string recording = dir + "/recording";
  // 1.8 m approaching and entering the prototype's elbow (S_E = 6.0 m): straight frames, the
  // elbow's detection and estimation, and the tee path's side reports. Small frames keep it fast.
  const std::string sim = BinDir() + "/etde-sim " + SourceDir() +
                          "/config/scenarios/prototype.yaml " + recording +
                          " --from 4.4 --to 6.2 --seed 7 -q --set camera.width=160 "
                          "--set camera.height=120";
  ASSERT_EQ(std::system((sim + " 2>" + dir + "/sim.log").c_str()), 0) << sim;

  int offline_rc = 0;
  const std::vector<std::string> expected =
      RunAndCapture(BinDir() + "/etde-offline " + recording, dir + "/offline.log", &offline_rc);
  ASSERT_EQ(offline_rc, 0) << "etde-offline failed, see " << dir << "/offline.log";
  ASSERT_GT(expected.size(), 30u);

  Observer observer(domain.domain);
  ProcessGroup procs;
  procs.Start("etde-pose", {}, dir + "/pose.log");
  procs.Start("etde-elbow", {}, dir + "/elbow.log");
  procs.Start("etde-tee", {}, dir + "/tee.log");
  // Every worker is up (its health arrived) before the first frame, so no path misses frame 0.
  ASSERT_TRUE(observer.PumpUntil(
      [&] {
        return observer.LatestHealth("pose") && observer.LatestHealth("elbow") &&
               observer.LatestHealth("tee");
      },
      20.0))
      << "components did not come up; logs in " << dir;
  observer.Pump(1.0);  // let their readers and writers match each other
  const pid_t camera = procs.Start("etde-camera", {"--recording", recording, "--wait-readers", "1"},
                                   dir + "/camera.log");

  ASSERT_TRUE(observer.PumpUntil([&] { return observer.reports.size() >= expected.size(); },
                                 30.0 + 0.1 * static_cast<double>(expected.size())))
      << "got " << observer.reports.size() << " of " << expected.size() << " reports; logs in "
      << dir;
  EXPECT_EQ(procs.Wait(camera, 10.0), 0);

  std::ofstream got(dir + "/dds_reports.jsonl");
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const FrameReport& r = observer.reports[i].report;
    EXPECT_FALSE(r.degraded) << "frame " << r.frame_index << " lost a path result (elbow "
                             << r.elbow.has_value() << ", tee " << r.tee.has_value() << ")";
    const auto dds_json = nlohmann::json::parse(offline::ReportToJsonLine(r));
    got << dds_json.dump() << '\n';
    const auto offline_json = nlohmann::json::parse(expected[i]);
    EXPECT_EQ(offline::CompareReportJson(offline_json, dds_json, 1e-6), "") << "frame " << i;
  }
  if (const etde_msg_Health* h = observer.LatestHealth("pose")) {
    EXPECT_EQ(h->late, 0u) << "results that came after their frame was declared missing";
  }
  // The run must exercise the feature paths, or equality would say little.
  int elbows = 0;
  for (const auto& line : expected) elbows += nlohmann::json::parse(line)["pipe_type"] == "elbow";
  EXPECT_GT(elbows, 3);
}

}  // namespace
}  // namespace etde::dds::test
