// The mixed-architecture run (issue 17): the ARM etde-pose, cross-compiled into build-<arch> and
// run under qemu-user, with the x86 etde-camera, etde-elbow and etde-tee on localhost DDS; its
// reports must equal x86 etde-offline on the same recording within 1e-6 (the same tolerance as
// tests/dds). Built by the x86 build; run by the target build's ctest (tests/cross/CMakeLists.txt),
// which names the target executable and the emulator:
//   ETDE_TARGET_POSE      path of the target's etde-pose
//   ETDE_TARGET_EMULATOR  the emulator command, words separated by spaces, the first a path
//                         (/usr/bin/qemu-arm -L <sysroot>)
//   ETDE_TARGET_ARCH      the target's name, for the messages
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "etde/offline/report_json.h"
#include "harness.h"

namespace etde::dds::test {
namespace {

std::string Env(const char* name) {
  const char* v = std::getenv(name);
  return v == nullptr ? std::string() : std::string(v);
}

// Largest |a - b| over the numbers found at the same place in both; `where` gets its path.
void MaxNumberDiff(const nlohmann::json& a, const nlohmann::json& b, const std::string& path,
                   double& max, std::string& where) {
  if (a.is_number() && b.is_number()) {
    const double d = std::abs(a.get<double>() - b.get<double>());
    if (d > max) {
      max = d;
      where = path;
    }
  } else if (a.is_object() && b.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (b.contains(it.key()))
        MaxNumberDiff(it.value(), b[it.key()], path + "." + it.key(), max, where);
    }
  } else if (a.is_array() && b.is_array()) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
      MaxNumberDiff(a[i], b[i], path + "[" + std::to_string(i) + "]", max, where);
  }
}

TEST(MixedArch, TargetPoseWithHostComponentsEqualsHostOffline) {
  const std::string pose = Env("ETDE_TARGET_POSE");
  const std::string emulator = Env("ETDE_TARGET_EMULATOR");
  const std::string arch = Env("ETDE_TARGET_ARCH");
  ASSERT_FALSE(pose.empty() || emulator.empty())
      << "ETDE_TARGET_POSE / ETDE_TARGET_EMULATOR not set: this test is run by a target build's "
         "ctest (tools/etde test --target armhf|arm64)";
  TestDomain domain("MixedArch.TargetPoseWithHostComponentsEqualsHostOffline." + arch);
  const std::string dir = TempDir("mixed_arch_" + arch);
  const OfflineReference ref = MakeOfflineReference(dir, kElbowApproach);
  ASSERT_EQ(ref.error, "");
  const std::vector<std::string>& expected = ref.reports;
  ASSERT_GT(expected.size(), 30u);

  std::vector<std::string> argv;
  std::istringstream words(emulator);
  for (std::string w; words >> w;) argv.push_back(w);
  argv.push_back(pose);

  Observer observer(domain.domain);
  ProcessGroup procs;
  procs.StartCommand(argv, dir + "/pose.log");
  procs.Start("etde-elbow", {}, dir + "/elbow.log");
  procs.Start("etde-tee", {}, dir + "/tee.log");
  ASSERT_TRUE(observer.PumpUntil(
      [&] {
        return observer.LatestHealth("pose") && observer.LatestHealth("elbow") &&
               observer.LatestHealth("tee");
      },
      60.0))
      << "components did not come up (the " << arch << " etde-pose under " << emulator
      << "); logs in " << dir;
  observer.Pump(1.0);  // let their readers and writers match each other
  // 5 Hz: the emulated pose step must finish a frame before the next one arrives (etde-pose
  // collects results between frames and gives them two configured frame periods).
  const pid_t camera = procs.Start(
      "etde-camera", {"--recording", ref.recording, "--wait-readers", "1", "--rate", "5"},
      dir + "/camera.log");
  ASSERT_TRUE(observer.PumpUntil([&] { return observer.reports.size() >= expected.size(); },
                                 60.0 + 0.5 * static_cast<double>(expected.size())))
      << "got " << observer.reports.size() << " of " << expected.size() << " reports; logs in "
      << dir;
  EXPECT_EQ(procs.Wait(camera, 10.0), 0);

  double max_diff = 0.0;
  std::string max_where = "(none)";
  double max_theta = 0.0;
  int elbows = 0;
  std::ofstream got(dir + "/dds_reports.jsonl");
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const FrameReport& r = observer.reports[i].report;
    EXPECT_FALSE(r.degraded) << "frame " << r.frame_index << " lost a path result";
    const auto dds_json = nlohmann::json::parse(offline::ReportToJsonLine(r));
    got << dds_json.dump() << '\n';
    const auto offline_json = nlohmann::json::parse(expected[i]);
    EXPECT_EQ(offline::CompareReportJson(offline_json, dds_json, 1e-6), "") << "frame " << i;
    MaxNumberDiff(offline_json, dds_json, "frame " + std::to_string(i), max_diff, max_where);
    if (offline_json["pipe_type"] == "elbow") {
      ++elbows;
      const auto& a = offline_json["elbow"]["theta_deg"];
      const auto& b = dds_json["elbow"]["theta_deg"];
      if (a.is_number() && b.is_number())
        max_theta = std::max(max_theta, std::abs(a.get<double>() - b.get<double>()));
    }
  }
  std::printf(
      "mixed %s: %zu reports, %d elbow; max |diff| %.3g at %s; max |theta_E diff| %.3g deg\n",
      arch.c_str(), expected.size(), elbows, max_diff, max_where.c_str(), max_theta);
  // The run must exercise the feature paths, or equality would say little.
  EXPECT_GT(elbows, 3);
}

}  // namespace
}  // namespace etde::dds::test
