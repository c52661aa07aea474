#include "harness.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "etde/dds/scheduling.h"
#include "etde/dds/shared_memory.h"
#include "etde/process/child_process.h"
#include "etde/process/run_command.h"

namespace etde::dds::test {

pid_t ProcessGroup::Start(const std::string& exe, const std::vector<std::string>& args,
                          const std::string& log) {
  return StartIn("", {}, exe, args, log);
}

pid_t ProcessGroup::StartIn(const std::string& netns, const std::vector<std::string>& env,
                            const std::string& exe, const std::vector<std::string>& args,
                            const std::string& log) {
  std::vector<std::string> argv_s = {BinDir() + "/" + exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  return StartArgv(netns, env, argv_s, log);
}

pid_t ProcessGroup::StartCommand(const std::vector<std::string>& argv, const std::string& log) {
  return StartArgv("", {}, argv, log);
}

pid_t ProcessGroup::StartClient(const std::vector<std::string>& argv, const std::string& log) {
  return StartArgv("", {}, argv, log, /*realtime=*/false);
}

pid_t ProcessGroup::StartArgv(const std::string& netns, const std::vector<std::string>& env,
                              const std::vector<std::string>& argv, const std::string& log,
                              bool realtime) {
  process::SpawnOptions options;
  options.argv = argv;
  options.log = log;
  options.env = env;
  options.netns = netns;
  // As deployed (deploy/etde@.service): real-time scheduling, so the timing the fault test
  // checks (loss within one deadline, complete again within 1 s) holds on a busy machine.
  // Without the privilege the components run as ordinary processes. (No allocation: this
  // process has DDS threads.)
  if (realtime) options.in_child = [] { ApplySchedulingErrno(kRealtimePath); };
  const pid_t pid = process::Spawn(options);
  if (pid > 0) children_[pid] = true;
  return pid;
}

void ProcessGroup::Kill(pid_t pid, int sig) {
  if (children_.count(pid) && children_[pid]) ::kill(-pid, sig);
}

int ProcessGroup::Wait(pid_t pid, double timeout_s) {
  const int code = process::WaitExit(pid, timeout_s);
  if (code == process::kStillRunning) return -1;
  children_[pid] = false;
  return code == process::kNotAChild ? -1 : code;
}

bool ProcessGroup::Running(pid_t pid) {
  if (!children_.count(pid) || !children_[pid]) return false;
  if (process::WaitExit(pid, 0.0) == process::kStillRunning) return true;
  children_[pid] = false;
  return false;
}

void ProcessGroup::StopAll() {
  std::vector<pid_t> live;
  for (auto& [pid, running] : children_) {
    if (running) live.push_back(pid);
    running = false;
  }
  process::StopGroups(live);
}

namespace {
// A previous test's RouDi may still be shutting down (its test process has just exited; its
// shell stops it 2 s later). A participant registered with it then would get its SIGTERM.
void WaitUntilNoRoudi() {
  for (int i = 0; i < 500 && (RoudiReachable() || std::filesystem::exists("/dev/shm/iceoryx_mgmt"));
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

Roudi::Roudi(const std::string& config, const std::string& log) {
  WaitUntilNoRoudi();
  process::SpawnOptions options;
  options.argv = RoudiUntilExitArgv(config, getpid());
  options.log = log;
  const pid_t pid = process::Spawn(options);
  if (pid <= 0) return;
  for (int i = 0; i < 500 && !up_; ++i) {  // RouDi maps its ~180 MB of segments first
    if (process::WaitExit(pid, 0.0) != process::kStillRunning) return;
    up_ = RoudiReachable();
    if (!up_) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

Transport TestTransport() {
  const char* t = std::getenv("ETDE_TEST_TRANSPORT");
  const std::string v = t ? t : "";
  if (v == "shm") return Transport::kShm;
  if (v == "shm-no-roudi") return Transport::kShmNoRoudi;
  return Transport::kUdp;
}

const char* ToString(Transport t) {
  switch (t) {
    case Transport::kUdp:
      return "udp";
    case Transport::kShm:
      return "shm";
    case Transport::kShmNoRoudi:
      return "shm-no-roudi";
  }
  return "?";
}

TestDomain::TestDomain(const std::string& test_name) : transport(TestTransport()) {
  // Held alone while the test runs: tests never hear each other (or a parallel build's, or a
  // benchmark's).
  const std::size_t h = std::hash<std::string>{}(test_name + std::to_string(getpid()));
  claim = std::make_unique<DomainClaim>(DomainClaim::kFirst + static_cast<int>(h % 230));
  domain = claim->id();
  config = ChooseLoopbackConfig(SourceDir() + "/deploy");
  if (!config.warning.empty()) std::fprintf(stderr, "warning: %s\n", config.warning.c_str());
  std::string uri = config.uri;
  if (transport != Transport::kUdp) {
    std::string name = test_name;
    std::replace(name.begin(), name.end(), '.', '_');
    trace_dir = TempDir("cyclone-trace-" + name);
    if (transport == Transport::kShmNoRoudi) WaitUntilNoRoudi();
    if (transport == Transport::kShm) {
      roudi = std::make_unique<Roudi>(SourceDir() + "/deploy/roudi.toml", trace_dir + "/roudi.log");
      if (!roudi->up())
        std::fprintf(stderr, "error: RouDi did not come up; see %s/roudi.log\n", trace_dir.c_str());
    }
    uri += ",file://" + SourceDir() + "/deploy/cyclonedds-shm.xml";
    uri +=
        ",<CycloneDDS><Domain Id=\"any\"><Tracing><Category>warning,shm</Category>"
        "<OutputFile>" +
        trace_dir +
        "/cyclone-${CYCLONEDDS_PID}.log</OutputFile>"
        "</Tracing></Domain></CycloneDDS>";
  }
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  setenv("ETDE_DOMAIN", std::to_string(domain).c_str(), 1);
}

int TestDomain::ShmEndpoints(const std::string& topic, bool reader) const {
  if (trace_dir.empty()) return 0;
  const std::string needle = std::string(reader ? "Reader" : "Writer") +
                             "'s topic name will be DDS:Cyclone:" + topic + "\n";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(trace_dir)) {
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string t = text.str();
    for (std::size_t at = t.find(needle); at != std::string::npos; at = t.find(needle, at + 1)) ++n;
  }
  return n;
}

std::vector<std::string> RunAndCapture(const std::string& command, const std::string& log,
                                       int* exit_code) {
  const process::CommandResult r = process::RunCommand(command + " 2>" + log);
  *exit_code = r.exit_code;
  return process::Lines(r.out);
}

OfflineReference MakeOfflineReference(const std::string& dir, const std::string& sim_args) {
  OfflineReference ref;
  ref.recording = dir + "/recording";
  const std::string sim = BinDir() + "/etde-sim " + SourceDir() +
                          "/config/scenarios/prototype.yaml " + ref.recording + " " + sim_args;
  if (std::system((sim + " 2>" + dir + "/sim.log").c_str()) != 0) {
    ref.error = "'" + sim + "' failed, see " + dir + "/sim.log";
    return ref;
  }
  int rc = 0;
  ref.lines = RunAndCapture(BinDir() + "/etde-offline " + ref.recording, dir + "/offline.log", &rc);
  if (rc != 0) ref.error = "etde-offline failed, see " + dir + "/offline.log";
  for (const std::string& line : ref.lines) {
    nlohmann::ordered_json j = nlohmann::ordered_json::parse(line, nullptr, false);
    if (j.is_object()) j.erase("tracks");
    ref.reports.push_back(j.dump());
  }
  return ref;
}

std::string BinDir() {
  return ETDE_BIN_DIR;
}
std::string SourceDir() {
  return ETDE_SOURCE_DIR;
}

std::string TempDir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(ETDE_TEST_TMP) / (name + "-" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace etde::dds::test

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/reader_waitset.h"

namespace etde::dds::test {

Observer::Observer(int domain, double frame_period_s)
    : participant_(domain, frame_period_s),
      report_reader_(participant_.CreateReader(Topic::kReport)),
      health_reader_(participant_.CreateReader(Topic::kHealth)),
      feature_reader_(participant_.CreateReader(Topic::kFeature)) {}

Observer::~Observer() {
  dds_sample_free(&feature_msg_, &etde_msg_FeatureTracks_desc, DDS_FREE_CONTENTS);
}

std::int64_t Observer::Now() {
  return MonotonicNs();
}

void Observer::Pump(double seconds) {
  const std::int64_t until = Now() + static_cast<std::int64_t>(seconds * 1e9);
  dds_sample_info_t info;
  do {
    bool any = false;
    while (TakeNext(report_reader_, &report_msg_, info)) {
      any = true;
      if (info.valid_data) {
        reports.push_back(
            {ReportFromWire(report_msg_), Now(), report_msg_.publish_ns, report_msg_.report_ns});
      }
    }
    while (TakeNext(health_reader_, &health_msg_, info)) {
      any = true;
      if (info.valid_data) health.push_back({health_msg_, Now()});
    }
    while (TakeNext(feature_reader_, &feature_msg_, info)) {
      any = true;
      if (info.valid_data) features.push_back(TracksFromWire(feature_msg_));
    }
    if (!any && Now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  } while (Now() < until);
}

bool Observer::WaitForReportWriters(int count, double timeout_s) {
  const std::int64_t until = Now() + static_cast<std::int64_t>(timeout_s * 1e9);
  while (true) {
    dds_subscription_matched_status_t st;
    if (dds_get_subscription_matched_status(report_reader_, &st) < 0) return false;
    if (static_cast<int>(st.current_count) >= count) return true;
    if (Now() >= until) return false;
    Pump(0.01);
  }
}

const etde_msg_Health* Observer::LatestHealth(const std::string& component) const {
  for (auto it = health.rbegin(); it != health.rend(); ++it) {
    if (component == it->health.component) return &it->health;
  }
  return nullptr;
}

bool StartWorkers(ProcessGroup& procs, Observer& observer, const std::string& dir) {
  procs.Start("etde-pose", {}, dir + "/pose.log");
  procs.Start("etde-elbow", {}, dir + "/elbow.log");
  procs.Start("etde-tee", {}, dir + "/tee.log");
  return observer.PumpUntil(
      [&] {
        return observer.LatestHealth("pose") && observer.LatestHealth("elbow") &&
               observer.LatestHealth("tee");
      },
      20.0);
}

std::string MonitorARecording(ProcessGroup& procs, Observer& observer, const std::string& dir,
                              const std::string& recording, std::vector<std::string> monitor_args,
                              std::size_t frames) {
  monitor_args.push_back("--until-frames");
  monitor_args.push_back(std::to_string(frames));
  const pid_t monitor = procs.Start("etde-monitor", monitor_args, dir + "/monitor.log");
  if (!observer.PumpUntil([&] { return observer.LatestHealth("monitor") != nullptr; }, 20.0))
    return "the monitor did not come up; logs in " + dir;
  observer.Pump(1.0);  // let the monitor's readers match etde-pose's writers
  const pid_t camera = procs.Start("etde-camera", {"--recording", recording, "--wait-readers", "1"},
                                   dir + "/camera.log");
  if (procs.Wait(camera, 60.0) != 0) return "etde-camera failed; logs in " + dir;
  if (procs.Wait(monitor, 30.0) != 0) return "the monitor did not get every report; logs in " + dir;
  return "";
}

}  // namespace etde::dds::test
