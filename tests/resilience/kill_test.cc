// Kill anything: each of etde-camera, etde-pose (ETDE), etde-elbow (EDE), etde-tee (TDE) and
// etde-monitor is killed with SIGKILL mid-run and restarted, and what the rest must do is
// asserted (deploy/README.md, "When a component dies", states the same):
//   camera:  ETDE resets its pose state (the first reports of the new stream have the poses of
//            a fresh ETDE on the same frames) and reports resume within 1 s of the first new
//            frame;
//   ETDE:    EDE and TDE keep running; reports resume, complete, within 1 s of ETDE coming up;
//   EDE/TDE: reports go on, degraded (that path's result missing), health shows it within one
//            deadline; complete again within 1 s of the restarted process coming up;
//   monitor: the PIG never notices: no report missing or degraded, no on-board component
//            leaves RUNNING; the restarted monitor receives reports; the killed one's report
//            file is line-complete.
// Every test also checks that nothing leaks: no process of its groups, no /dev/shm entry of its
// own processes left behind (one created during the test that one of them had open or mapped,
// or that carries one's pid in its name; other tests' and other users' entries, such as another
// RouDi's iceoryx_mgmt, are not the test's), nothing in its directory but the logs and JSON
// Lines it asked for; on shared memory
// (ETDE_TEST_TRANSPORT=shm) also no RouDi chunk: once every process is stopped, each pool has
// as many chunks in use as before the first one started (RouDi's introspection).
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/frame_input.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/roudi_pools.h"
#include "etde/offline/report_json.h"
#include "harness.h"

namespace etde::dds::test {
namespace {

namespace fs = std::filesystem;
constexpr double kPeriod = 0.1;  // config/etde.yaml camera.rate_hz = 10

std::set<std::string> ShmEntries() {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) names.insert(e.path().string());
  return names;
}

// The /dev/shm entries process `pid` has open (/proc/PID/fd) or mapped (/proc/PID/maps) now;
// an unlinked one ("... (deleted)") cannot be left behind and is not listed.
std::set<std::string> ShmEntriesUsedBy(pid_t pid) {
  std::set<std::string> used;
  const auto add = [&](const std::string& path) {
    if (path.rfind("/dev/shm/", 0) == 0 && path.find(" (deleted)") == std::string::npos)
      used.insert(path);
  };
  const std::string proc = "/proc/" + std::to_string(pid);
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator(proc + "/fd", ec)) {
    std::error_code link_ec;
    add(fs::read_symlink(fd.path(), link_ec).string());
  }
  std::ifstream maps(proc + "/maps");
  std::string line;
  while (std::getline(maps, line)) {
    const std::size_t at = line.find("/dev/shm/");
    if (at != std::string::npos) add(line.substr(at));
  }
  return used;
}

// Whether `entry`'s name holds `pid` as a whole number (iceoryx_rt_1234_5678 holds 1234).
bool NamesPid(const std::string& entry, pid_t pid) {
  const std::string name = fs::path(entry).filename().string();
  const std::string digits = std::to_string(pid);
  for (std::size_t at = name.find(digits); at != std::string::npos;
       at = name.find(digits, at + 1)) {
    const std::size_t end = at + digits.size();
    const bool starts = at == 0 || !std::isdigit(static_cast<unsigned char>(name[at - 1]));
    const bool ends = end == name.size() || !std::isdigit(static_cast<unsigned char>(name[end]));
    if (starts && ends) return true;
  }
  return false;
}

// The running pipeline (camera, ETDE, EDE, TDE, monitor) in a test's own domain and directory,
// and the observer's view of it, including the frames on etde/frame (for the camera's restart).
class KillTest : public ::testing::Test {
 protected:
  struct FrameSeen {
    std::uint64_t index;
    std::int64_t received_mono_ns;
  };

  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    domain_ = std::make_unique<TestDomain>("Kill." + name);
    dir_ = TempDir("kill_" + name);
    shm_before_ = ShmEntries();
    observer_ = std::make_unique<Observer>(domain_->domain, kPeriod);
    if (observer_->participant().transport().shared_memory) pools_before_ = ReadRoudiPools(3.0);
    // Both frame topics, as ETDE reads them (the camera loans etde/frame/shm chunks on shared
    // memory).
    frames_in_ = std::make_unique<FrameInput>(observer_->participant());
    pids_["pose"] = Track(procs_.Start("etde-pose", {}, dir_ + "/pose.log"));
    pids_["elbow"] = Track(procs_.Start("etde-elbow", {}, dir_ + "/elbow.log"));
    pids_["tee"] = Track(procs_.Start("etde-tee", {}, dir_ + "/tee.log"));
    pids_["monitor"] = StartMonitor("monitor");
    ASSERT_TRUE(PumpUntil(
        [&] {
          for (const char* c : {"pose", "elbow", "tee", "monitor"})
            if (!observer_->LatestHealth(c)) return false;
          return true;
        },
        20.0))
        << "the components did not all publish health; logs in " << dir_;
    ASSERT_TRUE(observer_->WaitForReportWriters(1, 10.0));
    Pump(1.0);
    pids_["camera"] = StartCamera("camera");
    ASSERT_TRUE(PumpUntil([&] { return CompleteAfter(0) >= 10; }, 20.0))
        << "no complete reports; logs in " << dir_;
  }

  void TearDown() override {
    StopAll();
    if (!pools_before_.empty()) ExpectNoChunkLeft();
    frames_in_.reset();
    observer_.reset();
    for (pid_t pid : started_) {
      EXPECT_NE(::kill(-pid, 0), 0) << "process group " << pid << " still exists";
    }
    // A new entry is this test's leak when one of its processes used it or named it after
    // itself; any other new entry belongs to something else on the machine (said, not failed).
    std::string leaked, foreign;
    for (const std::string& e : ShmEntries()) {
      if (shm_before_.count(e)) continue;
      bool own = shm_used_.count(e) > 0;
      for (pid_t pid : started_) own = own || NamesPid(e, pid);
      (own ? leaked : foreign) += " " + e;
    }
    EXPECT_TRUE(leaked.empty()) << "left behind in /dev/shm by this test's processes:" << leaked;
    if (!foreign.empty())
      std::printf("new in /dev/shm, not this test's processes' (ignored):%s\n", foreign.c_str());
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string ext = e.path().extension().string();
      EXPECT_TRUE(e.is_regular_file() && (ext == ".log" || ext == ".jsonl"))
          << "unexpected file left behind: " << e.path();
    }
  }

  // RouDi frees a killed process's chunks when its monitoring notices (~1.5 s): wait for the
  // pools to be back where they were, at most 6 s.
  void ExpectNoChunkLeft() {
    frames_in_.reset();  // the observer's own frame readers hold chunks too
    std::vector<RoudiPool> now;
    const auto same = [&] {
      if (now.size() != pools_before_.size()) return false;
      for (std::size_t i = 0; i < now.size(); ++i)
        if (now[i].used != pools_before_[i].used) return false;
      return true;
    };
    const std::int64_t until = MonotonicNs() + 6'000'000'000;
    do {
      now = ReadRoudiPools(1.5);
    } while (!same() && MonotonicNs() < until);
    ASSERT_EQ(now.size(), pools_before_.size()) << "RouDi's introspection did not answer";
    for (std::size_t i = 0; i < now.size(); ++i) {
      EXPECT_EQ(now[i].used, pools_before_[i].used)
          << "RouDi pool of " << now[i].chunk_payload_size << " B chunks: " << now[i].used
          << " in use after every process stopped, " << pools_before_[i].used << " before";
    }
    std::printf("RouDi pools after the run (payload B: used/chunks):");
    for (const RoudiPool& p : now)
      std::printf(" %u: %u/%u", p.chunk_payload_size, p.used, p.chunks);
    std::printf("\n");
  }

  pid_t StartCamera(const std::string& log) {
    // The live simulator, small frames, looping the approach to the elbow; same seed, same
    // frames after a restart. Two frame readers: ETDE's and the observer's.
    return Track(
        procs_.Start("etde-camera",
                     {"--scenario", SourceDir() + "/config/scenarios/prototype.yaml", "--from",
                      "4.0", "--to", "6.0", "--loop", "--scenario-set", "camera.width=160",
                      "--scenario-set", "camera.height=120", "--wait-readers", "2"},
                     dir_ + "/" + log + ".log"));
  }
  pid_t StartMonitor(const std::string& name) {
    return Track(procs_.Start("etde-monitor",
                              {"--plain", "--reports", dir_ + "/" + name + "-reports.jsonl",
                               "--events", dir_ + "/" + name + "-events.jsonl"},
                              dir_ + "/" + name + ".log"));
  }
  pid_t Restart(const std::string& component) {
    if (component == "camera") return pids_[component] = StartCamera("camera2");
    if (component == "monitor") return pids_[component] = StartMonitor("monitor2");
    const std::string exe = component == "pose" ? "etde-pose" : "etde-" + component;
    return pids_[component] = Track(procs_.Start(exe, {}, dir_ + "/" + component + "2.log"));
  }
  pid_t Track(pid_t pid) {
    started_.push_back(pid);
    return pid;
  }
  // Adds what the running processes have in /dev/shm to shm_used_: sampled while pumping, and
  // before any process is killed or stopped (a killed one cannot say afterwards).
  void NoteShmUse() {
    for (pid_t pid : started_) {
      if (!procs_.Running(pid)) continue;
      for (const std::string& e : ShmEntriesUsedBy(pid)) shm_used_.insert(e);
    }
    shm_noted_ns_ = Observer::Now();
  }
  void StopAll() {
    NoteShmUse();
    procs_.StopAll();
  }
  // SIGKILL, and the kill time.
  std::int64_t Kill(const std::string& component) {
    NoteShmUse();
    const std::int64_t t = Observer::Now();
    kill_realtime_ns_ = RealtimeNs();
    procs_.Kill(pids_[component], SIGKILL);
    EXPECT_EQ(procs_.Wait(pids_[component], 5.0), 128 + SIGKILL);
    return t;
  }

  void Pump(double seconds) {
    const std::int64_t until = Observer::Now() + static_cast<std::int64_t>(seconds * 1e9);
    do {
      if (Observer::Now() - shm_noted_ns_ > 250'000'000) NoteShmUse();
      observer_->Pump(0.01);
      FrameInput::Sample frame;
      while (frames_in_ && frames_in_->Take(frame)) {
        if (frame.info.valid_data) frames_.push_back({frame.view.frame_index, Observer::Now()});
      }
    } while (Observer::Now() < until);
  }
  template <typename Pred>
  bool PumpUntil(Pred predicate, double timeout_s) {
    const std::int64_t until = Observer::Now() + static_cast<std::int64_t>(timeout_s * 1e9);
    while (!predicate()) {
      if (Observer::Now() >= until) return false;
      Pump(0.02);
    }
    return true;
  }

  int CompleteAfter(std::int64_t t) const {
    int n = 0;
    for (const auto& r : observer_->reports) n += r.received_mono_ns > t && !r.report.degraded;
    return n;
  }
  const Observer::Report* FirstReportAfter(std::int64_t t, bool complete) const {
    for (const auto& r : observer_->reports)
      if (r.received_mono_ns > t && (!complete || !r.report.degraded)) return &r;
    return nullptr;
  }
  // When `component`'s first health sample after `t` arrived (its participant is up), 0: none.
  std::int64_t UpAfter(const std::string& component, std::int64_t t) {
    const auto up = [&] {
      for (const auto& h : observer_->health)
        if (h.received_mono_ns > t && component == h.health.component) return h.received_mono_ns;
      return std::int64_t{0};
    };
    PumpUntil([&] { return up() != 0; }, 10.0);
    return up();
  }
  static double Seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

  // EDE or TDE killed: degraded reports without that path, then complete within 1 s of the
  // restarted process coming up.
  void KillEstimator(const std::string& component) {
    const bool elbow = component == "elbow";
    const std::size_t health_before = observer_->health.size();
    const std::int64_t t_kill = Kill(component);
    Pump(2.0);
    // The reports of the frames the camera published after the kill: the killed process cannot
    // have answered those. (Not by arrival: a report of an earlier frame that the killed process
    // answered in time can arrive later, held for the other path's estimate or read late by
    // this observer, which runs at normal priority beside the real-time components.)
    std::size_t after = 0, degraded = 0;
    std::string not_degraded;  // the first report that is not as it must be
    for (const auto& r : observer_->reports) {
      if (r.publish_ns <= kill_realtime_ns_) continue;
      ++after;
      const bool this_missing = elbow ? !r.report.elbow : !r.report.tee;
      const bool other_present = elbow ? r.report.tee.has_value() : r.report.elbow.has_value();
      const bool as_expected = r.report.degraded && this_missing && other_present;
      degraded += as_expected;
      if (!as_expected && not_degraded.empty()) {
        not_degraded = "frame " + std::to_string(r.report.frame_index) + " (published " +
                       std::to_string((r.publish_ns - kill_realtime_ns_) / 1'000'000) +
                       " ms after the kill): degraded " + std::to_string(r.report.degraded) +
                       ", elbow " + std::to_string(r.report.elbow.has_value()) + ", tee " +
                       std::to_string(r.report.tee.has_value());
      }
    }
    EXPECT_GE(after, 10u) << "ETDE stopped publishing without " << component;
    EXPECT_EQ(degraded, after) << "reports of frames after the kill must be degraded, without "
                               << component << "; " << not_degraded;

    // Health shows the loss within one deadline of the estimates topic.
    const double deadline_s =
        DeadlineSeconds(elbow ? Topic::kElbowEstimate : Topic::kTeeEstimate, kPeriod);
    // Judged by the sample's own stamp (when ETDE published it), not by when this observer,
    // at normal priority beside the real-time components, got round to reading it.
    std::int64_t t_health = 0;
    for (std::size_t i = health_before; i < observer_->health.size() && t_health == 0; ++i) {
      const auto& h = observer_->health[i];
      if (std::string(h.health.component) == "pose" && h.health.state == etde_msg_STATE_DEGRADED)
        t_health = h.health.stamp_ns - kill_realtime_ns_ + t_kill;
    }
    ASSERT_NE(t_health, 0) << "pose never reported DEGRADED";
    EXPECT_LE(Seconds(t_health - t_kill), deadline_s)
        << "ETDE published DEGRADED " << (t_health - t_kill) * 1e-6 << " ms after the kill";
    EXPECT_GT(observer_->LatestHealth("pose")->degraded_reports, 0u);

    const std::int64_t t_restart = Observer::Now();
    Restart(component);
    ASSERT_TRUE(PumpUntil([&] { return CompleteAfter(t_restart) >= 1; }, 10.0))
        << "reports never complete again; logs in " << dir_;
    const std::int64_t t_complete = FirstReportAfter(t_restart, true)->received_mono_ns;
    const std::int64_t t_up = UpAfter(component, t_restart);
    ASSERT_NE(t_up, 0) << component << " published no health after its restart";
    EXPECT_LE(Seconds(t_complete - t_up), 1.0)
        << "complete " << (t_complete - t_up) * 1e-6 << " ms after " << component << " came up ("
        << (t_complete - t_restart) * 1e-6 << " ms after its start)";
    std::printf("%s: DEGRADED %.0f ms after the kill; complete %.0f ms after it came up\n",
                component.c_str(), (t_health - t_kill) * 1e-6, (t_complete - t_up) * 1e-6);
    Pump(0.5);
    EXPECT_FALSE(observer_->reports.back().report.degraded);
  }

  std::unique_ptr<TestDomain> domain_;
  std::string dir_;
  std::set<std::string> shm_before_;
  std::set<std::string> shm_used_;  // the /dev/shm entries this test's processes had open or mapped
  std::int64_t shm_noted_ns_ = 0;
  std::int64_t kill_realtime_ns_ = 0;    // CLOCK_REALTIME of the last kill (frames' publish_ns)
  std::vector<RoudiPool> pools_before_;  // on shared memory: RouDi's pools before any process
  std::unique_ptr<Observer> observer_;
  ProcessGroup procs_;
  std::map<std::string, pid_t> pids_;
  std::vector<pid_t> started_;
  std::unique_ptr<FrameInput> frames_in_;
  std::vector<FrameSeen> frames_;
};

TEST_F(KillTest, Camera) {
  const std::uint64_t last_before = observer_->reports.back().report.frame_index;
  const std::int64_t t_kill = Kill("camera");
  Pump(1.0);
  EXPECT_TRUE(procs_.Running(pids_["pose"]) && procs_.Running(pids_["elbow"]) &&
              procs_.Running(pids_["tee"]) && procs_.Running(pids_["monitor"]));
  const std::int64_t t_restart = Observer::Now();
  Restart("camera");
  // The first frame of the new stream (its indices start again at 0) and the new stream's
  // reports (after the restart, indices at or below the last one before the kill; a report can
  // be taken in the same pump as its frame, so not ordered by receive time).
  const auto first_new_frame = [&]() -> const FrameSeen* {
    for (const FrameSeen& f : frames_)
      if (f.received_mono_ns > t_restart && f.index <= last_before) return &f;
    return nullptr;
  };
  const auto new_stream = [&](const Observer::Report& r) {
    return r.received_mono_ns > t_restart && r.report.frame_index <= last_before;
  };
  const auto first_new_report = [&]() -> const Observer::Report* {
    for (const auto& r : observer_->reports)
      if (new_stream(r)) return &r;
    return nullptr;
  };
  ASSERT_TRUE(PumpUntil([&] { return first_new_frame() != nullptr; }, 20.0))
      << "the restarted camera published nothing; logs in " << dir_;
  const std::int64_t t_frame = first_new_frame()->received_mono_ns;
  ASSERT_TRUE(PumpUntil([&] { return first_new_report() != nullptr; }, 5.0))
      << "no report after the camera's restart; logs in " << dir_;
  const std::int64_t t_report = first_new_report()->received_mono_ns;
  EXPECT_LE(Seconds(t_report - t_frame), 1.0)
      << "reports resumed " << (t_report - t_frame) * 1e-6 << " ms after the first new frame";
  std::printf("camera: reports resumed %.0f ms after the first new frame (killed %.0f ms before)\n",
              (t_report - t_frame) * 1e-6, (t_frame - t_kill) * 1e-6);

  // ETDE reset its pose state: frames 0..4 of the new stream (the same frames: same seed) have
  // the poses the fresh ETDE gave them at the start of the test.
  constexpr std::uint64_t kCompared = 5;
  ASSERT_TRUE(PumpUntil(
      [&] {
        std::size_t n = 0;
        for (const auto& r : observer_->reports)
          n += new_stream(r) && r.report.frame_index < kCompared;
        return n >= kCompared;
      },
      5.0))
      << "frames 0.." << kCompared - 1 << " of the new stream were not all reported; logs in "
      << dir_;
  for (std::uint64_t k = 0; k < kCompared; ++k) {
    const Observer::Report *fresh = nullptr, *restarted = nullptr;
    for (const auto& r : observer_->reports) {
      if (r.report.frame_index != k) continue;
      if (r.received_mono_ns < t_kill && !fresh) fresh = &r;
      if (new_stream(r) && !restarted) restarted = &r;
    }
    ASSERT_NE(fresh, nullptr) << "frame " << k << " was not reported at the start";
    ASSERT_NE(restarted, nullptr) << "frame " << k << " was not reported after the restart";
    EXPECT_EQ(offline::ReportToJson(fresh->report)["pose"],
              offline::ReportToJson(restarted->report)["pose"])
        << "frame " << k << ": the pose after the camera's restart differs from a fresh ETDE's";
  }
}

TEST_F(KillTest, Etde) {
  const std::int64_t t_kill = Kill("pose");
  Pump(2.0);
  // EDE and TDE keep running: alive, and still publishing health.
  EXPECT_TRUE(procs_.Running(pids_["elbow"]));
  EXPECT_TRUE(procs_.Running(pids_["tee"]));
  EXPECT_NE(UpAfter("elbow", t_kill + 1'000'000'000), 0) << "EDE stopped publishing health";
  EXPECT_NE(UpAfter("tee", t_kill + 1'000'000'000), 0) << "TDE stopped publishing health";
  const std::int64_t t_restart = Observer::Now();
  Restart("pose");
  ASSERT_TRUE(PumpUntil([&] { return CompleteAfter(t_restart) >= 1; }, 15.0))
      << "no complete report after ETDE's restart; logs in " << dir_;
  const std::int64_t t_up = UpAfter("pose", t_restart);
  ASSERT_NE(t_up, 0);
  const std::int64_t t_first = FirstReportAfter(t_restart, false)->received_mono_ns;
  const std::int64_t t_complete = FirstReportAfter(t_restart, true)->received_mono_ns;
  EXPECT_LE(Seconds(t_first - t_up), 1.0)
      << "reports resumed " << (t_first - t_up) * 1e-6 << " ms after ETDE came up";
  EXPECT_LE(Seconds(t_complete - t_up), 1.0)
      << "complete " << (t_complete - t_up) * 1e-6 << " ms after ETDE came up";
  std::printf("ETDE: reports resumed %.0f ms, complete %.0f ms after it came up\n",
              (t_first - t_up) * 1e-6, (t_complete - t_up) * 1e-6);
}

TEST_F(KillTest, Ede) {
  KillEstimator("elbow");
}
TEST_F(KillTest, Tde) {
  KillEstimator("tee");
}

TEST_F(KillTest, Monitor) {
  const std::size_t health_before = observer_->health.size();
  const std::size_t reports_before = observer_->reports.size();
  Kill("monitor");
  Pump(1.0);
  const std::int64_t t_restart = Observer::Now();
  Restart("monitor");
  ASSERT_NE(UpAfter("monitor", t_restart), 0) << "the restarted monitor never came up";
  Pump(2.0);
  // The PIG never noticed: consecutive reports, none degraded, every on-board component RUNNING.
  ASSERT_GT(observer_->reports.size(), reports_before + 20);
  for (std::size_t i = reports_before; i < observer_->reports.size(); ++i) {
    const FrameReport& r = observer_->reports[i].report;
    EXPECT_EQ(r.frame_index, observer_->reports[i - 1].report.frame_index + 1)
        << "a report is missing before frame " << r.frame_index;
    EXPECT_FALSE(r.degraded) << "frame " << r.frame_index << " degraded";
  }
  for (std::size_t i = health_before; i < observer_->health.size(); ++i) {
    const etde_msg_Health& h = observer_->health[i].health;
    if (std::string(h.component) == "monitor") continue;
    EXPECT_EQ(h.state, etde_msg_STATE_RUNNING) << h.component << ": " << h.detail;
  }
  // The restarted monitor receives reports; the killed one's file holds whole lines only.
  StopAll();
  std::ifstream again(dir_ + "/monitor2-reports.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(again, line)) ++lines;
  EXPECT_GT(lines, 10) << "the restarted monitor wrote " << lines << " report lines";
  std::ifstream killed(dir_ + "/monitor-reports.jsonl", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(killed)),
                         std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  EXPECT_EQ(text.back(), '\n') << "the killed monitor's report file ends in a partial line";
  std::istringstream in(text);
  while (std::getline(in, line)) EXPECT_TRUE(nlohmann::json::accept(line)) << line;
}

}  // namespace
}  // namespace etde::dds::test
