// A deploy/netns-lab lab of the test's own (pig-main, pig-aux, surface with a prefix no other
// run uses), the Cyclone profiles etde-deploy makes from deploy/lab/hosts.yaml, and the check
// that nothing (namespace, veth, process) is left behind.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

#include "harness.h"

namespace etde::dds::test {

struct LinkBytes {
  std::uint64_t rx = 0, tx = 0;
};

class Lab {
 public:
  // `tag` (a few letters) and the pid make the prefix; `dir` receives profiles and logs.
  Lab(const std::string& tag, const std::string& dir);
  ~Lab();
  Lab(const Lab&) = delete;
  Lab& operator=(const Lab&) = delete;

  const std::string& error() const { return error_; }  // empty when the lab is up
  std::string Ns(const std::string& host) const { return prefix_ + host; }
  // deploy/netns-lab --prefix <prefix> <args>; returns whether it exited 0.
  bool Command(const std::string& args);
  // What `netns-lab onboard|tether cut|restore` does (ip link set <iface> down|up in pig-main),
  // without the script's start-up time, so the moment of the cut is known to a few ms.
  bool SetLink(const std::string& iface, bool up);
  LinkBytes Bytes(const std::string& host, const std::string& iface);
  // "CYCLONEDDS_URI=file://<dir>/profiles/<host>-<network>.xml"
  std::string ProfileEnv(const std::string& host, const std::string& network) const;
  std::string Profile(const std::string& host, const std::string& network) const;
  // Domain ids of the two networks for this test (distinct per test and run).
  int onboard_domain = 0;
  int tether_domain = 0;
  // Removes the lab; returns what was left afterwards (namespaces, interfaces in the root
  // namespace, running processes of `pids`), empty when nothing.
  std::string DownAndCheck(const std::vector<pid_t>& pids);

  // Every command the lab ran for the test (netns-lab, ip link), with CLOCK_REALTIME start and
  // end: what a latency spike is compared against.
  struct Action {
    std::int64_t start_ns = 0, end_ns = 0;
    std::string what;
  };
  const std::vector<Action>& actions() const { return actions_; }

 private:
  std::string prefix_;
  std::string dir_;
  std::string error_;
  bool up_ = false;
  std::vector<Action> actions_;
  int Run(const std::string& what, const std::string& cmd);
};

// Lines of a JSON Lines file written by another process (complete lines only).
std::vector<std::string> ReadLines(const std::string& path);

}  // namespace etde::dds::test
