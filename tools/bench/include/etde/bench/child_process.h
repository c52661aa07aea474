// The benchmark's child processes, started and stopped by the one spawner (etde::process): each
// in its own process group (so a stop reaches every thread and grandchild), stdout and stderr to
// a log; and what /proc says about a process while
// it runs (CPU, page faults, resident memory, open file descriptors, threads).
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace etde::bench {

struct Child {
  pid_t pid = -1;
  std::string name;  // the executable's file name
};

// Starts `exe` in its own process group, stdout and stderr to `log`, with our environment plus
// `extra_env` ("NAME=VALUE"). It inherits our scheduling policy.
Child Spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& log,
            const std::vector<std::string>& extra_env = {});

// Whether the child has not exited yet (reaps it when it has).
bool StillRunning(const Child& c);

// SIGTERM to every child's group, SIGKILL to those still running 5 s later; reaps them all.
void Stop(std::vector<Child>& children);

// CPU seconds (utime + stime) and page faults (minor + major) of a process, /proc/<pid>/stat.
struct ProcStat {
  double cpu_s = 0;
  double faults = 0;
};
ProcStat ReadProcStat(pid_t pid);

// Resident set (VmRSS), threads (/proc/<pid>/status) and open file descriptors
// (/proc/<pid>/fd) of a running process; `alive` is false when it has gone.
struct ProcFootprint {
  bool alive = false;
  long rss_kb = 0;
  int threads = 0;
  int fds = 0;
};
ProcFootprint ReadProcFootprint(pid_t pid);

}  // namespace etde::bench
