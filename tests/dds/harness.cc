#include "harness.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <thread>

#include "etde/dds/scheduling.h"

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

pid_t ProcessGroup::StartArgv(const std::string& netns, const std::vector<std::string>& env,
                              const std::vector<std::string>& argv_in, const std::string& log) {
  std::vector<std::string> argv_s = argv_in;
  const std::string path = argv_s.at(0);
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child's environment, built before the fork (no allocation after it).
  std::vector<std::string> env_s = env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string kv(*e);
    const std::string key = kv.substr(0, kv.find('=') + 1);
    bool overridden = false;
    for (const auto& o : env) overridden = overridden || o.rfind(key, 0) == 0;
    if (!overridden) env_s.push_back(kv);
  }
  std::vector<char*> envp;
  for (auto& e : env_s) envp.push_back(e.data());
  envp.push_back(nullptr);
  const int ns_fd = netns.empty() ? -1 : open(("/run/netns/" + netns).c_str(), O_RDONLY);
  if (!netns.empty() && ns_fd < 0) {
    std::perror(("/run/netns/" + netns).c_str());
    return -1;
  }
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);  // own group: a kill reaches everything it may have started
    if (ns_fd >= 0 && setns(ns_fd, CLONE_NEWNET) != 0) {
      std::perror("setns");
      _exit(127);
    }
    // As deployed (deploy/etde@.service): real-time scheduling, so the timing the fault test
    // checks (loss within one deadline, complete again within 1 s) holds on a busy machine.
    // Without the privilege the components run as ordinary processes. (No allocation here:
    // this process has DDS threads.)
    ApplySchedulingErrno(kRealtimePath);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execve(path.c_str(), argv.data(), envp.data());
    std::perror(path.c_str());
    _exit(127);
  }
  if (ns_fd >= 0) close(ns_fd);
  if (pid > 0) {
    setpgid(pid, pid);  // also here, so the group exists before we might signal it
    children_[pid] = true;
  }
  return pid;
}

void ProcessGroup::Kill(pid_t pid, int sig) {
  if (children_.count(pid) && children_[pid]) ::kill(-pid, sig);
}

int ProcessGroup::Wait(pid_t pid, double timeout_s) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) {
      children_[pid] = false;
      if (WIFEXITED(status)) return WEXITSTATUS(status);
      if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
      return -1;
    }
    if (r < 0) return -1;
    if (std::chrono::steady_clock::now() >= until) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

bool ProcessGroup::Running(pid_t pid) {
  if (!children_.count(pid) || !children_[pid]) return false;
  int status = 0;
  const pid_t r = waitpid(pid, &status, WNOHANG);
  if (r == pid) {
    children_[pid] = false;
    return false;
  }
  return r == 0;
}

void ProcessGroup::StopAll() {
  for (auto& [pid, live] : children_) {
    if (live) ::kill(-pid, SIGTERM);
  }
  for (auto& [pid, live] : children_) {
    if (live && Wait(pid, 3.0) == -1) {
      ::kill(-pid, SIGKILL);
      Wait(pid, 3.0);
    }
  }
}

TestDomain::TestDomain(const std::string& test_name) {
  // Distinct per test name and per run: tests never hear each other (or a parallel build's).
  const std::size_t h = std::hash<std::string>{}(test_name + std::to_string(getpid()));
  domain = 1 + static_cast<int>(h % 230);
  config = ChooseLoopbackConfig(SourceDir() + "/deploy");
  if (!config.warning.empty()) std::fprintf(stderr, "warning: %s\n", config.warning.c_str());
  setenv("CYCLONEDDS_URI", config.uri.c_str(), 1);
  setenv("ETDE_DOMAIN", std::to_string(domain).c_str(), 1);
}

std::vector<std::string> RunAndCapture(const std::string& command, const std::string& log,
                                       int* exit_code) {
  std::vector<std::string> lines;
  FILE* p = popen((command + " 2>" + log).c_str(), "r");
  if (p == nullptr) {
    *exit_code = -1;
    return lines;
  }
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
  ref.lines =
      RunAndCapture(BinDir() + "/etde-offline " + ref.recording, dir + "/offline.log", &rc);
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

}  // namespace etde::dds::test
