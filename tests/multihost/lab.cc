#include "lab.h"

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "etde/dds/clock.h"

namespace etde::dds::test {

Lab::Lab(const std::string& tag, const std::string& dir)
    : prefix_("etde-" + tag + std::to_string(getpid()) + "-"), dir_(dir) {
  const std::size_t h = std::hash<std::string>{}(tag + std::to_string(getpid()));
  onboard_domain = 1 + static_cast<int>(h % 114) * 2;  // odd 1..227; the tether's is the next
  tether_domain = onboard_domain + 1;
  if (geteuid() != 0) {
    error_ = "needs root (network namespaces)";
    return;
  }
  int rc = 0;
  RunAndCapture(BinDir() + "/etde-deploy " + SourceDir() + "/deploy/lab/hosts.yaml --out " + dir_ +
                    "/profiles",
                dir_ + "/deploy.log", &rc);
  if (rc != 0) {
    error_ = "etde-deploy failed, see " + dir_ + "/deploy.log";
    return;
  }
  if (!Command("up")) {
    error_ = "netns-lab up failed, see " + dir_ + "/lab.log";
    return;
  }
  up_ = true;
}

Lab::~Lab() {
  if (up_) Command("down");
}

int Lab::Run(const std::string& what, const std::string& cmd) {
  Action a{RealtimeNs(), 0, what};
  const int rc = std::system(cmd.c_str());
  a.end_ns = RealtimeNs();
  actions_.push_back(a);
  return rc;
}

bool Lab::Command(const std::string& args) {
  return Run(args, SourceDir() + "/deploy/netns-lab --prefix " + prefix_ + " " + args + " >>" +
                       dir_ + "/lab.log 2>&1") == 0;
}

bool Lab::SetLink(const std::string& iface, bool up) {
  return Run(std::string("ip link set ") + iface + (up ? " up" : " down"),
             "ip -n " + Ns("pig-main") + " link set " + iface + (up ? " up" : " down")) == 0;
}

LinkBytes Lab::Bytes(const std::string& host, const std::string& iface) {
  int rc = 0;
  Action a{RealtimeNs(), 0, "bytes " + host + " " + iface};
  const auto lines = RunAndCapture(
      SourceDir() + "/deploy/netns-lab --prefix " + prefix_ + " bytes " + host + " " + iface,
      dir_ + "/bytes.log", &rc);
  a.end_ns = RealtimeNs();
  actions_.push_back(a);
  LinkBytes b;
  if (rc == 0 && !lines.empty()) {
    std::istringstream in(lines[0]);
    in >> b.rx >> b.tx;
  }
  return b;
}

std::string Lab::Profile(const std::string& host, const std::string& network) const {
  return dir_ + "/profiles/" + host + "-" + network + ".xml";
}

std::string Lab::ProfileEnv(const std::string& host, const std::string& network) const {
  return "CYCLONEDDS_URI=file://" + Profile(host, network);
}

std::string Lab::DownAndCheck(const std::vector<pid_t>& pids) {
  std::string left;
  if (up_) {
    if (!Command("down")) left += "netns-lab down failed; ";
    up_ = false;
  }
  for (const char* host : {"pig-main", "pig-aux", "surface"}) {
    if (std::filesystem::exists("/run/netns/" + Ns(host))) left += "namespace " + Ns(host) + "; ";
  }
  // The lab's veths never exist in the root namespace; none may appear there.
  for (const char* iface : {"onboard0", "tether0"}) {
    if (std::filesystem::exists(std::string("/sys/class/net/") + iface)) {
      left += std::string("interface ") + iface + " in the root namespace; ";
    }
  }
  for (const pid_t pid : pids) {
    if (pid > 0 && (::kill(pid, 0) == 0 || errno != ESRCH)) {
      left += "process " + std::to_string(pid) + "; ";
    }
  }
  return left;
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t start = 0;
  for (std::size_t nl; (nl = all.find('\n', start)) != std::string::npos; start = nl + 1) {
    lines.push_back(all.substr(start, nl - start));
  }
  return lines;
}

}  // namespace etde::dds::test
