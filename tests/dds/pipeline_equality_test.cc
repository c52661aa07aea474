// The whole multi-process pipeline (camera replaying an etde-sim recording -> etde-pose ->
// etde-elbow + etde-tee -> reports and tracked features) gives the same numbers as etde-offline
// on the same frames, through an elbow: its approach, inside, and the straight after it.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "etde/offline/report_json.h"
#include "harness.h"

namespace etde::dds::test {
namespace {

// The frames took the path the transport says (harness.h), and health tells a fallback.
void ExpectTransport(const TestDomain& domain, const Observer& observer, const std::string& dir) {
  const etde_msg_Health* pose = observer.LatestHealth("pose");
  const etde_msg_Health* camera = observer.LatestHealth("camera");
  ASSERT_NE(pose, nullptr);
  ASSERT_NE(camera, nullptr);
  const std::string pose_detail = pose->detail, camera_detail = camera->detail;
  // With shared memory the camera writes loaned etde/frame/shm samples (its etde/frame writer is
  // the network fallback, never on iceoryx); etde-pose reads both topics.
  const int shm_readers = domain.ShmEndpoints("etde/frame/shm", true);
  const int shm_writers = domain.ShmEndpoints("etde/frame/shm", false);
  std::printf(
      "transport %s: iceoryx frame readers %d, writers %d; pose health \"%s\"; camera "
      "health \"%s\"\n",
      ToString(domain.transport), shm_readers, shm_writers, pose_detail.c_str(),
      camera_detail.c_str());
  const std::string no_roudi = "shared memory off: no RouDi";
  switch (domain.transport) {
    case Transport::kUdp:
      break;
    case Transport::kShm:
      EXPECT_EQ(shm_readers, 1) << "etde-pose's frame reader is not on iceoryx; traces in " << dir;
      EXPECT_EQ(shm_writers, 1) << "etde-camera's frame writer is not on iceoryx";
      EXPECT_EQ(pose_detail.find("shared memory"), std::string::npos) << pose_detail;
      EXPECT_EQ(camera_detail.find("shared memory"), std::string::npos) << camera_detail;
      break;
    case Transport::kShmNoRoudi:
      EXPECT_EQ(shm_readers + shm_writers, 0);
      EXPECT_NE(pose_detail.find(no_roudi), std::string::npos) << pose_detail;
      EXPECT_NE(camera_detail.find(no_roudi), std::string::npos) << camera_detail;
      break;
  }
}

TEST(DdsPipeline, FusedReportsEqualOfflineRunner) {
  TestDomain domain("DdsPipeline.FusedReportsEqualOfflineRunner");
  const std::string dir = TempDir("dds_equality");
  // 1.6 m approaching the prototype's elbow (S_E = 6.0 m), through it and 1.2 m beyond: straight
  // frames, the elbow's detection, estimation and track (opened, confirmed, closed), the bend
  // navigator inside the bend and the re-acquired pose after it, and the tee path's side
  // reports.
  const OfflineReference ref = MakeOfflineReference(dir, kThroughElbow);
  ASSERT_EQ(ref.error, "");
  const std::string& recording = ref.recording;
  const std::vector<std::string>& expected = ref.lines;  // with "tracks"
  ASSERT_GT(expected.size(), 30u);

  Observer observer(domain.domain);
  ProcessGroup procs;
  // Every worker is up (its health arrived) before the first frame, so no path misses frame 0.
  ASSERT_TRUE(StartWorkers(procs, observer, dir)) << "components did not come up; logs in " << dir;
  observer.Pump(1.0);  // let their readers and writers match each other
  const pid_t camera = procs.Start("etde-camera", {"--recording", recording, "--wait-readers", "1"},
                                   dir + "/camera.log");

  ASSERT_TRUE(observer.PumpUntil([&] { return observer.reports.size() >= expected.size(); },
                                 30.0 + 0.1 * static_cast<double>(expected.size())))
      << "got " << observer.reports.size() << " of " << expected.size() << " reports; logs in "
      << dir;
  EXPECT_EQ(procs.Wait(camera, 10.0), 0);

  // Each report's tracks follow it on etde/feature.
  ASSERT_TRUE(observer.PumpUntil([&] { return observer.features.size() >= expected.size(); }, 10.0))
      << "got " << observer.features.size() << " feature samples for " << expected.size()
      << " reports; logs in " << dir;
  std::map<std::uint64_t, const FeatureTracks*> tracks_of;
  for (const FeatureTracks& t : observer.features) tracks_of[t.frame_index] = &t;

  std::ofstream got(dir + "/dds_reports.jsonl");
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const FrameReport& r = observer.reports[i].report;
    EXPECT_FALSE(r.degraded) << "frame " << r.frame_index << " lost a path result (elbow "
                             << r.elbow.has_value() << ", tee " << r.tee.has_value() << ")";
    const auto t = tracks_of.find(r.frame_index);
    ASSERT_NE(t, tracks_of.end()) << "no etde/feature sample for frame " << r.frame_index;
    const auto dds_json = nlohmann::json::parse(offline::ReportToJsonLine(r, *t->second));
    got << dds_json.dump() << '\n';
    const auto offline_json = nlohmann::json::parse(expected[i]);
    EXPECT_EQ(offline::CompareReportJson(offline_json, dds_json, 1e-6), "") << "frame " << i;
  }
  if (const etde_msg_Health* h = observer.LatestHealth("pose")) {
    EXPECT_EQ(h->late, 0u) << "results that came after their frame was declared missing";
  }
  ExpectTransport(domain, observer, dir);
  // The run must exercise the feature paths, or equality would say little.
  int elbows = 0, confirmed = 0, closed = 0, inside = 0, after = 0;
  for (const auto& line : expected) {
    const auto j = nlohmann::json::parse(line);
    elbows += j["pipe_type"] == "elbow";
    for (const auto& track : j["tracks"]) {
      confirmed += track["status"] == "confirmed";
      closed += track["status"] == "closed";
    }
    if (j["bend"].is_object() && j["bend"]["state"] == "inside") ++inside;
    if (inside > 0 && j["bend"].is_null() && !j["pose"]["d_max"].is_null()) ++after;
  }
  EXPECT_GT(elbows, 3);
  EXPECT_GT(confirmed, 3) << "the elbow's track must be confirmed over several frames";
  EXPECT_GE(closed, 1) << "the elbow's track must close after the bend";
  EXPECT_GT(inside, 10) << "the run does not go through the bend";
  EXPECT_GT(after, 3) << "no re-acquired straight-pipe pose after the bend";
}

}  // namespace
}  // namespace etde::dds::test
