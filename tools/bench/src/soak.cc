#include "etde/bench/soak.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <thread>
#include <vector>

#include "etde/bench/percentiles.h"
#include "etde/bench/proc_stats.h"
#include "etde/bench/wakeup_probe.h"
#include "etde/dds/clock.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/signals.h"
#include "etde/io/errors.h"
#include "etde/process/child_process.h"
#include "etde_msgs.h"

namespace etde::bench {
namespace {

using namespace etde::dds;

// What the pipeline delivered in one interval, seen by the soak's own report reader.
struct PipelineWindow {
  std::vector<double> latency_ms;  // camera publish -> report received here
  std::uint64_t reports = 0, lost = 0, warmup_lost = 0, degraded = 0, restarts = 0;
};

struct Component {
  std::string name;  // the executable's
  pid_t pid = -1;
};

struct ProcessSample {
  std::string name;
  ProcFootprint footprint;
  double cpu_percent = 0;
};

struct Row {
  Percentiles latency;
  std::uint64_t reports = 0, lost = 0, warmup_lost = 0, degraded = 0, restarts = 0;
  std::vector<ProcessSample> processes;  // in the order the children were started
  WakeupWindow machine;                  // the wake-up probe over the same interval
};

double Mb(long kb) {
  return static_cast<double>(kb) / 1024.0;
}

}  // namespace

double ParseDuration(const std::string& text) {
  static const std::regex re(R"(\s*([0-9]+(?:\.[0-9]+)?)\s*(s|m|h)?\s*)");
  std::smatch m;
  if (!std::regex_match(text, m, re)) {
    throw etde::io::ConfigError("--soak '" + text +
                                "': need a duration such as 120, 120s, 2m or 1h");
  }
  const double v = std::stod(m[1]);
  const std::string unit = m[2];
  return unit == "h" ? v * 3600 : unit == "m" ? v * 60 : v;
}

int RunSoak(const SoakOptions& o) {
  if (!(o.interval_s >= 1)) throw etde::io::ConfigError("--soak-interval: must be >= 1 s");
  const int intervals = static_cast<int>(std::lround(o.duration_s / o.interval_s));
  if (intervals < 2) {
    throw etde::io::ConfigError("--soak: need at least two intervals of " +
                                std::to_string(o.interval_s) +
                                " s (growth is measured after the first)");
  }
  const std::string rate = std::to_string(o.rate_hz);
  const std::vector<std::string> common = {"--domain", std::to_string(o.domain), "--set",
                                           "camera.rate_hz=" + rate};
  std::vector<Component> children;
  const auto start = [&](const std::string& exe, const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {o.bin_dir + "/" + exe};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    children.push_back({exe, etde::process::Spawn({.argv = argv,
                                                   .log = o.logs + "/" + exe + ".log",
                                                   .env = {},
                                                   .netns = {},
                                                   .in_child = nullptr})});
  };
  for (const char* exe : {"etde-pose", "etde-elbow", "etde-tee"}) start(exe, {});
  start("etde-monitor", {"--plain", "--events", o.logs + "/etde-monitor-events.jsonl"});

  int rc = 0;
  std::vector<Row> rows;
  bool machine_realtime = false;
  std::string stopped_early;
  {
    Participant participant(o.domain, 1.0 / o.rate_hz);
    WakeupProbe probe;
    const dds_entity_t reader = participant.CreateReader(Topic::kReport);
    ReaderWaitSet waitset(participant.handle(), {reader});
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    // 64 preloaded frames approaching the elbow (every path busy), cycled without end; the frame
    // index keeps increasing, so a gap in the reports' indices is a lost frame.
    start("etde-camera",
          {"--scenario", o.scenario, "--from", "4.6", "--preload", "64", "--rate", rate});

    etde_msg_FrameReport msg{};
    dds_sample_info_t info;
    PipelineWindow window;
    std::map<pid_t, ProcStat> cpu_before;
    bool have_last = false;
    std::uint64_t last_index = 0;
    std::int64_t t_first = 0, next_sample = 0, last_report = 0;
    const std::int64_t interval_ns = static_cast<std::int64_t>(o.interval_s * 1e9);
    const std::int64_t started = MonotonicNs();
    const auto warmup_ns = static_cast<std::int64_t>(o.warmup_s * 1e9);
    while (!StopRequested()) {
      waitset.Wait(DDS_MSECS(100));
      const std::int64_t now = MonotonicNs();
      while (TakeNext(reader, &msg, info)) {
        if (!info.valid_data) continue;
        if (t_first == 0) {
          t_first = now;
          next_sample = t_first + interval_ns;
          for (const Component& c : children) cpu_before[c.pid] = ReadProcStat(c.pid);
          probe.TakeWindow();  // the probe's windows start with the first interval's
        }
        last_report = now;
        window.latency_ms.push_back(static_cast<double>(RealtimeNs() - msg.publish_ns) * 1e-6);
        ++window.reports;
        window.degraded += msg.degraded;
        if (have_last && msg.frame_index > last_index + 1) {
          const std::uint64_t gap = msg.frame_index - last_index - 1;
          (now - t_first < warmup_ns ? window.warmup_lost : window.lost) += gap;
          std::fprintf(
              stderr, "  soak: %llu frame(s) lost (%llu..%llu), %.1f s after the first report\n",
              static_cast<unsigned long long>(gap), static_cast<unsigned long long>(last_index + 1),
              static_cast<unsigned long long>(msg.frame_index - 1),
              static_cast<double>(now - t_first) * 1e-9);
        } else if (have_last && msg.frame_index <= last_index) {
          ++window.restarts;  // a component restarted the stream: not expected in a soak
        }
        have_last = true;
        last_index = msg.frame_index;
      }
      if (t_first == 0 && now - started > 60'000'000'000LL) {
        stopped_early = "no report within 60 s of the start";
        break;
      }
      if (t_first != 0 && now - last_report > 3'000'000'000LL) {
        stopped_early = "no report for 3 s";
        break;
      }
      if (t_first == 0 || now < next_sample) continue;
      Row row;
      row.latency = Summarize(std::move(window.latency_ms));
      row.reports = window.reports;
      row.lost = window.lost;
      row.warmup_lost = window.warmup_lost;
      row.degraded = window.degraded;
      row.restarts = window.restarts;
      row.machine = probe.TakeWindow();
      window = {};
      window.latency_ms.reserve(static_cast<std::size_t>(o.interval_s * o.rate_hz * 1.5));
      for (const Component& c : children) {
        const ProcStat cpu = ReadProcStat(c.pid);
        row.processes.push_back({c.name, ReadProcFootprint(c.pid),
                                 100.0 * (cpu.cpu_s - cpu_before[c.pid].cpu_s) / o.interval_s});
        cpu_before[c.pid] = cpu;
      }
      rows.push_back(std::move(row));
      std::fprintf(stderr, "  soak: interval %zu/%d done\n", rows.size(), intervals);
      next_sample += interval_ns;
      if (static_cast<int>(rows.size()) >= intervals) break;
    }
    if (StopRequested() && stopped_early.empty()) stopped_early = "interrupted";
    machine_realtime = probe.realtime();
    dds_sample_free(&msg, &etde_msg_FrameReport_desc, DDS_FREE_CONTENTS);
  }
  std::vector<pid_t> pids;
  for (const Component& c : children) pids.push_back(c.pid);
  etde::process::StopGroups(pids, 5.0);

  // Per interval: the pipeline, then each process; soak.csv has the same figures.
  std::ofstream csv(o.logs + "/soak.csv");
  csv << "interval,process,rss_kb,fds,threads,cpu_percent,reports,lost,degraded,p50_ms,p99_ms,"
         "max_ms,probe_max_late_ms,probe_late_10ms\n";
  std::printf(
      "\n## etde-dds-bench --soak %.0f s (%.0f Hz, 640x480 frames, interval %.0f s, scheduling "
      "%s)\n\n",
      o.duration_s, o.rate_hz, o.interval_s, o.sched.c_str());
  std::printf(
      "| interval | reports | lost | degraded | camera->report p50 / p99 / max ms | machine: "
      "wake-up probe max late ms / wake-ups > 10 ms late (%s) |\n"
      "|---|---|---|---|---|---|\n",
      machine_realtime ? "SCHED_FIFO 99, 1 ms period" : "not real-time: FIFO refused");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::printf("| %zu | %llu | %llu | %llu | %.2f / %.2f / %.2f | %.1f / %llu |\n", i + 1,
                static_cast<unsigned long long>(r.reports), static_cast<unsigned long long>(r.lost),
                static_cast<unsigned long long>(r.degraded), r.latency.p50, r.latency.p99,
                r.latency.max, r.machine.max_late_ms,
                static_cast<unsigned long long>(r.machine.late_10ms));
    for (const ProcessSample& p : r.processes) {
      csv << i + 1 << ',' << p.name << ',' << p.footprint.rss_kb << ',' << p.footprint.fds << ','
          << p.footprint.threads << ',' << p.cpu_percent << ',' << r.reports << ',' << r.lost << ','
          << r.degraded << ',' << r.latency.p50 << ',' << r.latency.p99 << ',' << r.latency.max
          << ',' << r.machine.max_late_ms << ',' << r.machine.late_10ms << '\n';
    }
  }
  if (!rows.empty()) {
    std::printf("\n| interval |");
    for (const ProcessSample& p : rows[0].processes)
      std::printf(" %s RSS MB / fds / threads / CPU %% |", p.name.c_str());
    std::printf("\n|---|");
    for (std::size_t k = 0; k < rows[0].processes.size(); ++k) std::printf("---|");
    std::printf("\n");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      std::printf("| %zu |", i + 1);
      for (const ProcessSample& p : rows[i].processes) {
        if (!p.footprint.alive) {
          std::printf(" exited |");
          continue;
        }
        std::printf(" %.2f / %d / %d / %.0f |", Mb(p.footprint.rss_kb), p.footprint.fds,
                    p.footprint.threads, p.cpu_percent);
      }
      std::printf("\n");
    }
  }

  // The verdict: growth after the first interval, constant fds and threads, nothing lost.
  std::vector<std::string> failures;
  if (!stopped_early.empty()) failures.push_back("stopped early: " + stopped_early);
  if (!rows.empty()) {
    const Row& first = rows.front();
    const Row& final_row = rows.back();
    const double hours = static_cast<double>(rows.size() - 1) * o.interval_s / 3600.0;
    std::printf(
        "\n| process | RSS MB after interval 1 / at the end | growth MB (per hour) | fds min / "
        "max | threads min / max |\n|---|---|---|---|---|\n");
    for (std::size_t k = 0; k < first.processes.size(); ++k) {
      const ProcessSample& a = first.processes[k];
      const ProcessSample& b = final_row.processes[k];
      int fd_min = a.footprint.fds, fd_max = fd_min, th_min = a.footprint.threads, th_max = th_min;
      bool exited = false;
      for (const Row& r : rows) {
        const ProcFootprint& f = r.processes[k].footprint;
        exited |= !f.alive;
        fd_min = std::min(fd_min, f.fds);
        fd_max = std::max(fd_max, f.fds);
        th_min = std::min(th_min, f.threads);
        th_max = std::max(th_max, f.threads);
      }
      const double growth = Mb(b.footprint.rss_kb - a.footprint.rss_kb);
      std::printf("| %s | %.2f / %.2f | %+.3f (%+.2f) | %d / %d | %d / %d |\n", a.name.c_str(),
                  Mb(a.footprint.rss_kb), Mb(b.footprint.rss_kb), growth,
                  hours > 0 ? growth / hours : 0.0, fd_min, fd_max, th_min, th_max);
      if (exited) failures.push_back(a.name + " exited during the soak");
      if (growth > o.rss_growth_mb) {
        char line[160];
        std::snprintf(line, sizeof line,
                      "%s: RSS grew %.3f MB after the first interval (bound %.3f MB)",
                      a.name.c_str(), growth, o.rss_growth_mb);
        failures.push_back(line);
      }
      if (fd_min != fd_max)
        failures.push_back(a.name + ": open fds varied " + std::to_string(fd_min) + ".." +
                           std::to_string(fd_max));
      if (th_min != th_max)
        failures.push_back(a.name + ": threads varied " + std::to_string(th_min) + ".." +
                           std::to_string(th_max));
    }
    std::uint64_t lost = 0, warmup_lost = 0, restarts = 0, degraded = 0;
    double p99_min = 1e300, p99_max = 0;
    for (const Row& r : rows) {
      lost += r.lost;
      warmup_lost += r.warmup_lost;
      restarts += r.restarts;
      degraded += r.degraded;
      p99_min = std::min(p99_min, r.latency.p99);
      p99_max = std::max(p99_max, r.latency.p99);
    }
    std::printf(
        "\nframes lost %llu (and %llu in the first %.1f s, warm-up), degraded reports %llu, "
        "stream restarts %llu; per-interval p99 "
        "%.2f..%.2f ms (spread %.2f ms; the issue's target is within 20 ms: printed, not "
        "asserted, as the machine's load decides it)\n",
        static_cast<unsigned long long>(lost), static_cast<unsigned long long>(warmup_lost),
        o.warmup_s, static_cast<unsigned long long>(degraded),
        static_cast<unsigned long long>(restarts), p99_min, p99_max, p99_max - p99_min);
    if (lost > 0) {
      // Say whether the machine held off even the probe for two frame periods in those
      // intervals: then the loss is the machine's starvation, not a fault in the pipeline.
      const double two_periods_ms = 2e3 / o.rate_hz;
      std::uint64_t lost_in_stalls = 0;
      for (const Row& r : rows)
        if (r.machine.max_late_ms >= two_periods_ms) lost_in_stalls += r.lost;
      char line[200];
      std::snprintf(line, sizeof line,
                    "%llu frame(s) lost, %llu of them in intervals where the wake-up probe was "
                    "held off >= %.0f ms (two frame periods)",
                    static_cast<unsigned long long>(lost),
                    static_cast<unsigned long long>(lost_in_stalls), two_periods_ms);
      failures.push_back(line);
    }
    if (restarts > 0)
      failures.push_back("the frame stream restarted " + std::to_string(restarts) + " time(s)");
  }
  for (const std::string& f : failures)
    std::fprintf(stderr, "etde-dds-bench: soak failed: %s\n", f.c_str());
  std::printf("\nsoak: %s\n", failures.empty() ? "PASS" : "FAIL");
  rc = failures.empty() ? etde::io::kExitOk : etde::io::kExitRuntimeError;
  std::fflush(stdout);
  return rc;
}

}  // namespace etde::bench
