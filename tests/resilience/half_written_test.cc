// Nothing half-written: etde-sim and etde-offline killed (SIGKILL) or interrupted (SIGINT, as
// Ctrl-C) mid-write leave no file a reader accepts as complete (docs/conventions.md, "Output
// files"): the recording is refused as incomplete by RecordingReader and by etde-offline,
// saying so; simulation.json is complete or absent; etde-offline's JSON Lines are whole lines,
// fewer than the recording's frames.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "etde/io/errors.h"
#include "etde/io/recording.h"
#include "harness.h"

namespace etde::dds::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

int CountFrameFiles(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    n += e.path().filename().string().rfind("frame_", 0) == 0 && e.path().extension() == ".pcd";
  return n;
}

std::vector<std::string> Lines(const fs::path& file, bool* ends_in_newline) {
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  *ends_in_newline = text.empty() || text.back() == '\n';
  std::vector<std::string> lines;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);) lines.push_back(line);
  return lines;
}

// Waits until `done()` or `timeout_s`; false on timeout.
template <typename Pred>
bool WaitFor(Pred done, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::string OfflineError(const std::string& recording, const std::string& dir, int* rc) {
  RunAndCapture(BinDir() + "/etde-offline " + recording + " >/dev/null", dir + "/offline.err", rc);
  std::ifstream in(dir + "/offline.err");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// `command` through the shell, which exec's it (the signal reaches it) at normal scheduling:
// ProcessGroup gives its children SCHED_FIFO, under which a writer could finish before this
// (normal-priority) test gets the CPU to kill it.
std::vector<std::string> Unprivileged(const std::string& command) {
  return {"/bin/sh", "-c", "exec chrt --other 0 " + command};
}

class KilledSim : public ::testing::TestWithParam<int> {};

TEST_P(KilledSim, LeavesARecordingEveryReaderRefuses) {
  const int sig = GetParam();
  const std::string dir = TempDir(std::string("killed_sim_") + (sig == SIGKILL ? "kill" : "int"));
  const std::string recording = dir + "/recording";
  ProcessGroup procs;
  // 6 m at 10 Hz: ~120 frames of 320 x 240, far more than are written before the kill.
  const pid_t sim =
      procs.StartCommand(Unprivileged(BinDir() + "/etde-sim " + SourceDir() +
                                      "/config/scenarios/prototype.yaml " + recording +
                                      " --from 0 --to 6 -q --set camera.width=320 --set "
                                      "camera.height=240"),
                         dir + "/sim.log");
  ASSERT_TRUE(WaitFor([&] { return CountFrameFiles(recording) >= 5; }, 60.0))
      << "etde-sim wrote no frames; see " << dir << "/sim.log";
  procs.Kill(sim, sig);
  const int code = procs.Wait(sim, 10.0);
  EXPECT_EQ(code, 128 + sig) << "etde-sim ended some other way (it must not finish the recording)";

  EXPECT_FALSE(fs::exists(recording + "/frames.csv"));
  for (const auto& e : fs::directory_iterator(recording)) {
    if (e.path().extension() == ".partial") continue;  // named as incomplete
    if (e.path().filename() == "simulation.json") {    // complete or absent
      std::ifstream in(e.path());
      EXPECT_TRUE(nlohmann::json::accept(in)) << e.path() << " is half-written";
    }
  }
  try {
    io::RecordingReader reader(recording);
    ADD_FAILURE() << "RecordingReader accepted a recording whose writer was killed ("
                  << reader.size() << " frames)";
  } catch (const io::IoError& e) {
    EXPECT_THAT(e.what(), HasSubstr("incomplete recording"));
  }
  int rc = 0;
  const std::string err = OfflineError(recording, dir, &rc);
  EXPECT_NE(rc, 0);
  EXPECT_THAT(err, HasSubstr("incomplete recording")) << err;
  if (!HasFailure()) fs::remove_all(recording);
}

INSTANTIATE_TEST_SUITE_P(Signals, KilledSim, ::testing::Values(SIGKILL, SIGINT),
                         [](const auto& info) { return info.param == SIGKILL ? "Kill" : "Int"; });

TEST(HalfWritten, AFinishedSimRecordingIsAccepted) {
  // The control: the same command left to finish gives a recording the reader accepts, with
  // as many frames as simulation.json says.
  const std::string dir = TempDir("finished_sim");
  int rc = 0;
  RunAndCapture(BinDir() + "/etde-sim " + SourceDir() + "/config/scenarios/prototype.yaml " + dir +
                    "/recording --from 0 --to 0.5 -q --set camera.width=80 --set camera.height=60",
                dir + "/sim.log", &rc);
  ASSERT_EQ(rc, 0) << "see " << dir << "/sim.log";
  io::RecordingReader reader(dir + "/recording");
  std::ifstream info(dir + "/recording/simulation.json");
  EXPECT_EQ(reader.size(), nlohmann::json::parse(info).at("frames").get<std::size_t>());
  EXPECT_FALSE(fs::exists(dir + "/recording/frames.csv.partial"));
}

class KilledOffline : public ::testing::TestWithParam<int> {};

TEST_P(KilledOffline, LeavesWholeLinesOnly) {
  const int sig = GetParam();
  const std::string dir =
      TempDir(std::string("killed_offline_") + (sig == SIGKILL ? "kill" : "int"));
  const std::string recording = dir + "/recording";
  int rc = 0;
  // 8 m at 10 Hz, 320 x 240: long enough for etde-offline to be killed mid-run.
  RunAndCapture(BinDir() + "/etde-sim " + SourceDir() + "/config/scenarios/prototype.yaml " +
                    recording +
                    " --from 0 --to 8 -q --set camera.width=320 --set "
                    "camera.height=240",
                dir + "/sim.log", &rc);
  ASSERT_EQ(rc, 0) << "see " << dir << "/sim.log";
  const std::size_t frames = io::RecordingReader(recording).size();

  ProcessGroup procs;
  const std::string out = dir + "/offline.jsonl", preview = dir + "/preview.jsonl";
  const pid_t offline =
      procs.StartCommand(Unprivileged(BinDir() + "/etde-offline --quiet --preview " + preview +
                                      " " + recording + " >" + out),
                         dir + "/offline.log");
  bool whole = true;
  ASSERT_TRUE(WaitFor([&] { return Lines(out, &whole).size() >= 5; }, 60.0))
      << "etde-offline printed nothing; see " << dir << "/offline.log";
  procs.Kill(offline, sig);
  EXPECT_EQ(procs.Wait(offline, 10.0), 128 + sig);

  const std::vector<std::string> lines = Lines(out, &whole);
  EXPECT_TRUE(whole) << out << " ends in a partial line";
  EXPECT_LT(lines.size(), frames) << "etde-offline finished before it was killed";
  for (const std::string& line : lines) EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  const std::vector<std::string> preview_lines = Lines(preview, &whole);
  EXPECT_TRUE(whole) << preview << " ends in a partial line";
  for (const std::string& line : preview_lines) EXPECT_TRUE(nlohmann::json::accept(line));
  if (!HasFailure()) fs::remove_all(recording);  // ~200 MB
}

INSTANTIATE_TEST_SUITE_P(Signals, KilledOffline, ::testing::Values(SIGKILL, SIGINT),
                         [](const auto& info) { return info.param == SIGKILL ? "Kill" : "Int"; });

}  // namespace
}  // namespace etde::dds::test
