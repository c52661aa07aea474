// The soak: the whole DDS pipeline (etde-camera, etde-pose, etde-elbow, etde-tee, etde-monitor)
// at a fixed rate for a long time, sampled once per interval (a minute by default): resident
// memory, open file descriptors, threads and CPU of each process; camera->report latency
// p50/p99/max, reports lost and degraded in the interval, and how late the machine woke a
// SCHED_FIFO 99 thread (wakeup_probe.h), which tells a starved machine from a slow pipeline. It
// fails when a process grows or dies
// (see SoakOptions and RunSoak); latencies are printed, never judged (a shared machine's load
// decides them).
#pragma once

#include <string>

namespace etde::bench {

struct SoakOptions {
  double duration_s = 120;  // at least two intervals: growth is measured from the first one on
  double interval_s = 60;
  double rate_hz = 30;
  // The bound on each process's RSS growth from the end of the first interval (warm-up: heap,
  // Cyclone's buffers, page cache of the preloaded frames) to the end of the run.
  double rss_growth_mb = 1.0;
  // Reports lost in the first warmup_s after the first report (discovery, first-touch page
  // faults) are counted apart and do not fail the soak.
  double warmup_s = 1.0;
  int domain = 0;
  std::string bin_dir;   // the component executables
  std::string logs;      // their logs, soak.csv and the monitor's events
  std::string scenario;  // the camera's scenario YAML
  std::string sched;     // the scheduling every process runs with (for the table's title)
};

// "90", "90s", "2m", "1h" -> seconds; throws etde::io::ConfigError on anything else.
double ParseDuration(const std::string& text);

// Runs the soak, prints its Markdown tables on stdout (progress on stderr) and returns 0 when,
// after the first interval, no process's RSS grew more than rss_growth_mb, every process kept
// its number of open fds and threads, none exited, and no frame was lost (a gap in the report
// frame indices) after the warm-up; 1 otherwise, with what failed.
int RunSoak(const SoakOptions& options);

}  // namespace etde::bench
