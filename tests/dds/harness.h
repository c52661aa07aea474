// What the DDS integration tests share: child processes that cannot outlive the test (each in
// its own process group, SIGTERM then SIGKILL on teardown, even when an assertion fails), a
// domain id of the test's own, the loopback Cyclone profile, and in-process subscribers.
#pragma once

#include <sys/types.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "etde/dds/loopback_config.h"

namespace etde::dds::test {

class ProcessGroup {
 public:
  ProcessGroup() = default;
  ~ProcessGroup() { StopAll(); }
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  // Starts bin_dir/`exe` with `args`; stdout and stderr go to `log`. Returns the pid.
  pid_t Start(const std::string& exe, const std::vector<std::string>& args, const std::string& log);
  // The same inside network namespace `netns` (/run/netns/NAME, e.g. a deploy/netns-lab host),
  // with `env` ("KEY=VALUE") added to this process's environment.
  pid_t StartIn(const std::string& netns, const std::vector<std::string>& env,
                const std::string& exe, const std::vector<std::string>& args,
                const std::string& log);
  // Starts `argv`: argv[0] is a path (not searched for), another build's executable or an
  // emulator running one.
  pid_t StartCommand(const std::vector<std::string>& argv, const std::string& log);
  // Starts `argv` as StartCommand does but at normal scheduling: a test's own client (node, a
  // browser), which must not compete with the components at real-time priority.
  pid_t StartClient(const std::vector<std::string>& argv, const std::string& log);
  void Kill(pid_t pid, int sig);
  // Waits up to `timeout_s` for `pid` to exit; returns its exit code, or -1 on timeout, or
  // 128 + signal when it was killed.
  int Wait(pid_t pid, double timeout_s);
  bool Running(pid_t pid);
  // SIGTERM to every group still running, SIGKILL after 3 s; reaps them all.
  void StopAll();

 private:
  pid_t StartArgv(const std::string& netns, const std::vector<std::string>& env,
                  const std::vector<std::string>& argv, const std::string& log,
                  bool realtime = true);
  std::map<pid_t, bool> children_;  // pid -> still to reap
};

// A RouDi of the test's own (iox-roudi -c `config`), up and answering when the constructor
// returns. It outlives this process by design: RouDi sends SIGTERM to every process still
// registered with it when it stops, and a process that had a shared-memory participant stays
// registered until it exits (Cyclone never shuts its iceoryx runtime down). So a small shell
// started beside it stops it (SIGTERM, then RouDi removes its /dev/shm segments and /tmp/roudi)
// once this process has exited, and the next test's Roudi waits for that. iceoryx 2.0's RouDi
// is one per machine (fixed socket and segment names), so the tests that start one hold
// ctest's RESOURCE_LOCK roudi (tests/dds/CMakeLists.txt).
class Roudi {
 public:
  Roudi(const std::string& config, const std::string& log);
  Roudi(const Roudi&) = delete;
  Roudi& operator=(const Roudi&) = delete;
  bool up() const { return up_; }

 private:
  bool up_ = false;
};

// The transport the DDS integration tests run on, from $ETDE_TEST_TRANSPORT (ctest runs each
// binary once per transport, tests/dds/CMakeLists.txt):
//   (unset) or "udp"   the loopback profile, as before;
//   "shm"              + deploy/cyclonedds-shm.xml with a RouDi of deploy/roudi.toml;
//   "shm-no-roudi"     shared memory asked for, no RouDi: every component falls back.
enum class Transport { kUdp, kShm, kShmNoRoudi };
Transport TestTransport();
const char* ToString(Transport t);

// A domain id in 1..230 derived from the test's name and pid and not in use on the machine, and
// the environment (CYCLONEDDS_URI, ETDE_DOMAIN) set for this process and its children; on a
// shared-memory transport also the RouDi (before any participant) and a Cyclone trace of the
// "shm" category per process in `trace_dir` (cyclone-PID.log), which says which readers and
// writers took the iceoryx path.
struct TestDomain {
  int domain = 0;
  LoopbackConfig config;
  Transport transport = Transport::kUdp;
  std::string trace_dir;
  std::unique_ptr<Roudi> roudi;
  explicit TestDomain(const std::string& test_name);
  // The processes' Cyclone traces that name `topic` as an iceoryx reader or writer
  // ("Reader's topic name will be DDS:Cyclone:etde/frame"): how many.
  int ShmEndpoints(const std::string& topic, bool reader) const;
};

// Runs `command` through the shell (stderr to `log`) and returns its stdout lines; `exit_code`
// gets pclose's status (0 on success).
std::vector<std::string> RunAndCapture(const std::string& command, const std::string& log,
                                       int* exit_code);

// A recording rendered by etde-sim and what etde-offline reports for it: the reference a DDS
// run of the same frames is compared against.
struct OfflineReference {
  std::string recording;  // dir/recording
  // etde-offline's JSON lines, one per frame, without "tracks": what etde/report carries.
  std::vector<std::string> reports;
  std::vector<std::string> lines;  // etde-offline's lines as printed (with "tracks")
  std::string error;               // empty on success, else what failed and where its log is
};
// Runs `etde-sim prototype.yaml dir/recording <sim_args>`, then etde-offline on the result.
OfflineReference MakeOfflineReference(const std::string& dir, const std::string& sim_args);
// 1.8 m approaching and entering the prototype's elbow (S_E = 6.0 m) in 160 x 120 frames.
inline constexpr const char* kElbowApproach =
    "--from 4.4 --to 6.2 --seed 7 -q --set camera.width=160 --set camera.height=120";
// The same approach, then through the elbow (1.5D 90°: E_E at 7.2 m) into the following
// straight, past the point where the elbow's track closes: the bend navigator's inside and
// leaving states, the pose re-acquired after it and the closed track (320 × 240: at 160 × 120
// the tangent, and so Δx_E, is not measured and no bend starts).
inline constexpr const char* kThroughElbow =
    "--from 4.4 --to 8.4 --seed 7 -q --set camera.width=320 --set camera.height=240";

std::string BinDir();                          // where the component executables are
std::string SourceDir();                       // the source tree
std::string TempDir(const std::string& name);  // fresh, empty directory under the build tree

}  // namespace etde::dds::test

#include <cstdint>
#include <memory>

#include "etde/dds/participant.h"
#include "etde/estimates.h"
#include "etde/feature_tracker.h"
#include "etde_msgs.h"

namespace etde::dds::test {

// The test's own view of the bus: every report and health sample, with arrival time.
class Observer {
 public:
  struct Report {
    FrameReport report;
    std::int64_t received_mono_ns;
    std::int64_t publish_ns;
    std::int64_t report_ns;  // when ETDE published it (FrameReport.report_ns on the wire)
  };
  struct HealthSample {
    etde_msg_Health health;
    std::int64_t received_mono_ns;
  };
  explicit Observer(int domain, double frame_period_s = 0.1);
  ~Observer();
  // Takes whatever has arrived for `seconds` (0: just what is there now).
  void Pump(double seconds);
  // Pumps until `predicate()` holds or `timeout_s` passes; returns whether it held.
  template <typename Pred>
  bool PumpUntil(Pred predicate, double timeout_s) {
    const std::int64_t until = Now() + static_cast<std::int64_t>(timeout_s * 1e9);
    while (!predicate()) {
      if (Now() >= until) return false;
      Pump(0.02);
    }
    return true;
  }
  // Waits until the report reader has matched `count` writers (reports are volatile: one
  // published before the match is not delivered).
  bool WaitForReportWriters(int count, double timeout_s);
  // Latest health of `component` (nullptr before any).
  const etde_msg_Health* LatestHealth(const std::string& component) const;
  static std::int64_t Now();

  Participant& participant() { return participant_; }
  std::vector<Report> reports;
  std::vector<HealthSample> health;
  std::vector<FeatureTracks> features;  // etde/feature, in arrival order

 private:
  Participant participant_;
  dds_entity_t report_reader_;
  dds_entity_t health_reader_;
  etde_msg_FrameReport report_msg_{};
  etde_msg_Health health_msg_{};
  dds_entity_t feature_reader_;
  etde_msg_FeatureTracks feature_msg_{};
};

// Starts etde-pose, etde-elbow and etde-tee (logs in `dir`) and waits up to 20 s until each has
// published health; returns whether they all did.
bool StartWorkers(ProcessGroup& procs, Observer& observer, const std::string& dir);

// With the workers running: starts etde-monitor with `monitor_args` and --until-frames `frames`
// (log in `dir`), waits until it is up and matched, replays `recording` through etde-camera and
// waits for both to exit. Returns "" when both exited 0, else what failed (with where the logs
// are).
std::string MonitorARecording(ProcessGroup& procs, Observer& observer, const std::string& dir,
                              const std::string& recording, std::vector<std::string> monitor_args,
                              std::size_t frames);

}  // namespace etde::dds::test
