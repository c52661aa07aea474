// etde-dds-bench: full 640x480 frames through the DDS components on localhost.
//   1. camera -> report latency p50/p99/max at each --rates (etde-camera preloading simulated
//      frames, etde-pose, etde-elbow, etde-tee as separate processes), frames lost, CPU per
//      component from /proc/<pid>/stat;
//   2. the raw frame hop: a 4,915,200-byte etde::msg::PointCloudFrame ping-ponged between two
//      processes, against `ddsperf ping/pong` with the same payload size, the same Cyclone
//      profile and the same rate, in the same run (ratio of the median round trips).
// Prints a table on stdout; progress on stderr.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/loopback_config.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/signals.h"
#include "etde/io/errors.h"

namespace {

using namespace etde::dds;

std::string g_bin_dir;

struct Child {
  pid_t pid = -1;
  std::string name;
};

Child Spawn(const std::string& exe, const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv_s = {exe};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  setpgid(pid, pid);
  return {pid, exe.substr(exe.rfind('/') + 1)};
}

void Stop(std::vector<Child>& children) {
  for (auto& c : children) kill(-c.pid, SIGTERM);
  for (auto& c : children) {
    for (int i = 0; i < 50; ++i) {
      if (waitpid(c.pid, nullptr, WNOHANG) == c.pid) {
        c.pid = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    if (c.pid > 0) {
      kill(-c.pid, SIGKILL);
      waitpid(c.pid, nullptr, 0);
    }
  }
  children.clear();
}

double CpuSeconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream rest(s.substr(close + 2));
  std::string field;
  std::vector<std::string> f;
  while (rest >> field) f.push_back(field);
  if (f.size() < 13) return 0;
  // Fields 14 and 15 of stat (utime, stime) are 11 and 12 after the state field.
  return (std::stod(f[11]) + std::stod(f[12])) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Percentiles {
  double p50 = 0, p99 = 0, max = 0;
  std::size_t n = 0;
};
Percentiles Summarize(std::vector<double> v) {
  Percentiles p;
  p.n = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.p50 = v[v.size() / 2];
  p.p99 = v[std::min(v.size() - 1, (v.size() * 99) / 100)];
  p.max = v.back();
  return p;
}

struct PipelineResult {
  double rate = 0;
  std::uint64_t frames = 0, reports = 0, degraded = 0;
  Percentiles latency_ms, etde_ms;
  std::map<std::string, double> cpu_percent;
};

PipelineResult RunPipeline(int domain, double rate, std::uint64_t frames, const std::string& logs,
                           const std::string& scenario) {
  PipelineResult res;
  res.rate = rate;
  res.frames = frames;
  const std::string rate_set = "camera.rate_hz=" + std::to_string(rate);
  const std::vector<std::string> common = {"--domain", std::to_string(domain), "--set", rate_set};
  std::vector<Child> children;
  for (const char* exe : {"etde-pose", "etde-elbow", "etde-tee"}) {
    children.push_back(Spawn(g_bin_dir + "/" + exe, common, logs + "/" + exe + ".log"));
  }
  Participant participant(domain, 1.0 / rate);
  const dds_entity_t reader = participant.CreateReader(Topic::kReport);
  ReaderWaitSet waitset(participant.handle(), {reader});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  std::vector<std::string> cam = common;
  // 64 preloaded frames approaching the elbow (every path busy), cycled.
  const std::vector<std::string> cam_args = {"--scenario", scenario,
                                             "--from",     "4.6",
                                             "--preload",  "64",
                                             "--rate",     std::to_string(rate),
                                             "--count",    std::to_string(frames)};
  cam.insert(cam.end(), cam_args.begin(), cam_args.end());
  children.push_back(Spawn(g_bin_dir + "/etde-camera", cam, logs + "/etde-camera.log"));

  etde_msg_FrameReport msg{};
  dds_sample_info_t info;
  std::vector<double> latency, etde;
  std::set<std::uint64_t> seen;
  std::map<std::string, double> cpu0;
  std::int64_t t0 = 0;
  std::int64_t last = MonotonicNs();
  const double budget_s = static_cast<double>(frames) / rate + 90.0;  // + preload time
  const std::int64_t give_up = MonotonicNs() + static_cast<std::int64_t>(budget_s * 1e9);
  while (!StopRequested() && MonotonicNs() < give_up) {
    waitset.Wait(DDS_MSECS(100));
    while (TakeNext(reader, &msg, info)) {
      if (!info.valid_data) continue;
      const std::int64_t now_rt = RealtimeNs();
      if (t0 == 0) {
        t0 = MonotonicNs();
        for (auto& c : children) cpu0[c.name] = CpuSeconds(c.pid);
      }
      last = MonotonicNs();
      if (!seen.insert(msg.frame_index).second) continue;
      latency.push_back(static_cast<double>(now_rt - msg.publish_ns) * 1e-6);
      etde.push_back(static_cast<double>(msg.report_ns - msg.publish_ns) * 1e-6);
      res.degraded += msg.degraded;
      if (seen.size() % 300 == 0) {
        std::fprintf(stderr, "\r  %.0f Hz: %zu/%llu reports", rate, seen.size(),
                     static_cast<unsigned long long>(frames));
      }
    }
    if (seen.size() >= frames) break;
    if (t0 != 0 && MonotonicNs() - last > 3000000000LL) break;  // camera done, rest lost
  }
  const double wall = static_cast<double>(last - t0) * 1e-9;
  for (auto& c : children) {
    res.cpu_percent[c.name] = wall > 0 ? 100.0 * (CpuSeconds(c.pid) - cpu0[c.name]) / wall : 0;
  }
  std::fprintf(stderr, "\n");
  dds_sample_free(&msg, &etde_msg_FrameReport_desc, DDS_FREE_CONTENTS);
  Stop(children);
  res.reports = seen.size();
  res.latency_ms = Summarize(latency);
  res.etde_ms = Summarize(etde);
  return res;
}

// The frame hop's two topics with the frame QoS (infinite deadline: a ping-pong is not a
// stream). The ping side writes "ping" and reads "pong"; the pong side the other way round.
enum class HopSide { kPing, kPong };
struct HopEndpoints {
  dds_entity_t reader;
  dds_entity_t writer;
};
HopEndpoints CreateHopEndpoints(Participant& participant, HopSide side) {
  dds_qos_t* qos = MakeQos(Topic::kFrame, 0.1);
  dds_qset_deadline(qos, DDS_INFINITY);
  const auto topic = [&](const char* name) {
    return Check(
        dds_create_topic(participant.handle(), &etde_msg_PointCloudFrame_desc, name, qos, nullptr),
        name);
  };
  const dds_entity_t ping_t = topic("etde/bench/ping");
  const dds_entity_t pong_t = topic("etde/bench/pong");
  const bool ping = side == HopSide::kPing;
  const HopEndpoints endpoints{
      Check(dds_create_reader(participant.handle(), ping ? pong_t : ping_t, qos, nullptr),
            "hop reader"),
      Check(dds_create_writer(participant.handle(), ping ? ping_t : pong_t, qos, nullptr),
            "hop writer")};
  dds_delete_qos(qos);
  return endpoints;
}

// Pong side of the frame hop: echoes every ping frame back.
int RunPong(int domain) {
  InstallStopHandlers();
  Participant participant(domain, 0.1);
  const auto [reader, writer] = CreateHopEndpoints(participant, HopSide::kPong);
  ReaderWaitSet waitset(participant.handle(), {reader});
  etde_msg_PointCloudFrame msg{};
  dds_sample_info_t info;
  while (!StopRequested()) {
    waitset.Wait(DDS_MSECS(100));
    while (TakeNext(reader, &msg, info)) {
      if (info.valid_data) dds_write(writer, &msg);
    }
  }
  dds_sample_free(&msg, &etde_msg_PointCloudFrame_desc, DDS_FREE_CONTENTS);
  return 0;
}

Percentiles RunHop(int domain, double rate, int samples, const std::string& self,
                   const std::string& logs) {
  std::vector<Child> children = {
      Spawn(self, {"--pong", "--domain", std::to_string(domain)}, logs + "/pong.log")};
  std::vector<double> rtt;
  {
    Participant participant(domain, 0.1);
    const auto [reader, writer] = CreateHopEndpoints(participant, HopSide::kPing);
    ReaderWaitSet waitset(participant.handle(), {reader});
    WaitForReaders(writer, 1, 20.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    etde::Frame frame;
    frame.width = 640;
    frame.height = 480;
    frame.points.assign(640 * 480, etde::PointXYZI{1.0f, 0.5f, 0.25f, 100.0f});
    etde_msg_PointCloudFrame out{}, in{};
    dds_sample_info_t info;
    const auto period = static_cast<std::int64_t>(1e9 / rate);
    const std::int64_t start = MonotonicNs();
    for (int i = 0; i < samples + 5 && !StopRequested(); ++i) {
      SleepUntilMonotonicNs(start + i * period);
      frame.meta.index = static_cast<std::uint64_t>(i);
      const std::int64_t t = MonotonicNs();
      FrameToWire(frame, "bench", t, out);
      dds_write(writer, &out);
      const std::int64_t until = t + 1000000000;
      bool got = false;
      while (!got && MonotonicNs() < until) {
        waitset.Wait(DDS_MSECS(50));
        while (TakeNext(reader, &in, info)) {
          if (info.valid_data && in.frame_index == frame.meta.index) got = true;
        }
      }
      // One hop = half the round trip (as ddsperf reports it); the first 5 are warm-up.
      if (got && i >= 5) rtt.push_back(0.5 * static_cast<double>(MonotonicNs() - t) * 1e-6);
    }
    dds_sample_free(&in, &etde_msg_PointCloudFrame_desc, DDS_FREE_CONTENTS);
  }
  Stop(children);
  return Summarize(rtt);
}

// ddsperf ping/pong, same payload, rate, domain and Cyclone profile; per-second lines
// "... size 4915200 mean X us min X us 50% X us 90% X us 99% X us max X us cnt N", where
// ddsperf's figures are already one hop: (receive time - ping time) / 2 (ddsperf.c, process_pong).
Percentiles RunDdsperf(int domain, double rate, int seconds, const std::string& logs) {
  const std::string d = std::to_string(domain);
  std::vector<Child> children = {Spawn("/usr/bin/ddsperf",
                                       {"-i", d, "-D", std::to_string(seconds + 4), "pong"},
                                       logs + "/ddsperf-pong.log")};
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::string cmd = "/usr/bin/ddsperf -i " + d + " -D " + std::to_string(seconds) + " ping " +
                          std::to_string(static_cast<int>(rate)) + "Hz size 4915200 > " + logs +
                          "/ddsperf-ping.log 2>&1";
  const int rc = std::system(cmd.c_str());
  Stop(children);
  Percentiles p;
  std::ifstream in(logs + "/ddsperf-ping.log");
  const std::regex line(
      R"(size 4915200 mean ([0-9.]+)us min ([0-9.]+)us 50% ([0-9.]+)us 90% ([0-9.]+)us 99% ([0-9.]+)us max ([0-9.]+)us cnt ([0-9]+))");
  std::string s;
  std::vector<double> p50s, p99s;
  bool first = true;
  while (std::getline(in, s)) {
    std::smatch m;
    if (!std::regex_search(s, m, line)) continue;
    if (first) {  // the first second includes discovery and warm-up
      first = false;
      continue;
    }
    p50s.push_back(std::stod(m[3]) * 1e-3);
    p99s.push_back(std::stod(m[5]) * 1e-3);
    p.max = std::max(p.max, std::stod(m[6]) * 1e-3);
    p.n += std::stoul(m[7]);
  }
  if (!p50s.empty()) {
    std::sort(p50s.begin(), p50s.end());
    std::sort(p99s.begin(), p99s.end());
    p.p50 = p50s[p50s.size() / 2];  // median of the per-second medians
    p.p99 = p99s[p99s.size() / 2];
  }
  if (rc != 0) std::fprintf(stderr, "etde-dds-bench: ddsperf exited with %d (see its log)\n", rc);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-dds-bench: DDS latency, loss and CPU of the component pipeline with full "
      "640x480 frames on localhost, and the frame hop against ddsperf (same run)."};
  std::vector<double> rates = {10.0, 30.0};
  std::vector<std::uint64_t> frames = {300, 3000};
  int hop_samples = 300;
  bool pong = false, skip_pipeline = false;
  int domain = -1;
  app.add_option("--rates", rates, "frame rates to measure, Hz (default 10 30)");
  app.add_option("--frames", frames, "frames per rate (default 300 3000)");
  app.add_option("--hop-samples", hop_samples, "ping-pong samples for the frame hop (default 300)");
  app.add_flag("--skip-pipeline", skip_pipeline, "only the frame hop against ddsperf");
  app.add_option("--domain", domain, "DDS domain id (default: random)");
  app.add_flag("--pong", pong, "internal: the echo side of the frame hop");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  g_bin_dir = ETDE_BIN_DIR;
  return etde::io::RunReportingErrors("etde-dds-bench", [&]() -> int {
    if (pong) return RunPong(domain);
    if (rates.size() != frames.size())
      throw etde::io::ConfigError("--rates and --frames differ in length");
    const LoopbackConfig config = ChooseLoopbackConfig(std::string(ETDE_SOURCE_DIR) + "/deploy");
    if (!config.warning.empty()) std::fprintf(stderr, "warning: %s\n", config.warning.c_str());
    setenv("CYCLONEDDS_URI", config.uri.c_str(), 1);
    if (domain < 0) domain = 1 + static_cast<int>(getpid() % 230);
    const std::string logs = std::string(ETDE_BIN_DIR) + "/../dds_bench_logs";
    std::system(("mkdir -p " + logs).c_str());
    std::fprintf(stderr, "etde-dds-bench: domain %d, %s, logs in %s\n", domain, config.uri.c_str(),
                 logs.c_str());
    InstallStopHandlers();
    std::vector<PipelineResult> results;
    if (!skip_pipeline) {
      for (std::size_t i = 0; i < rates.size(); ++i) {
        std::fprintf(stderr, "pipeline at %.0f Hz, %llu frames...\n", rates[i],
                     static_cast<unsigned long long>(frames[i]));
        results.push_back(
            RunPipeline(domain, rates[i], frames[i], logs,
                        std::string(ETDE_SOURCE_DIR) + "/config/scenarios/prototype.yaml"));
      }
    }
    const double hop_rate = 30.0;
    std::fprintf(stderr, "frame hop (etde PointCloudFrame ping-pong, 30 Hz)...\n");
    const Percentiles ours = RunHop(domain, hop_rate, hop_samples, "/proc/self/exe", logs);
    std::fprintf(stderr, "ddsperf ping/pong, size 4915200, 30 Hz...\n");
    const Percentiles ref = RunDdsperf(domain, hop_rate, std::max(5, hop_samples / 30), logs);

    std::printf("\n## etde-dds-bench (640x480 frames, 4,915,200 B of points, %s)\n\n",
                config.full ? "cyclonedds-loopback.xml" : "cyclonedds-loopback-nomin.xml");
    if (!results.empty()) {
      std::printf(
          "| rate | frames | reports | lost | degraded | camera->report p50 / p99 / max ms | "
          "camera->ETDE publish p50 / p99 ms | CPU %% camera / pose / elbow / tee |\n");
      std::printf("|---|---|---|---|---|---|---|---|\n");
      for (const auto& r : results) {
        std::printf(
            "| %.0f Hz | %llu | %llu | %llu | %llu | %.2f / %.2f / %.2f | %.2f / %.2f | %.0f / "
            "%.0f / %.0f / %.0f |\n",
            r.rate, static_cast<unsigned long long>(r.frames),
            static_cast<unsigned long long>(r.reports),
            static_cast<unsigned long long>(r.frames - std::min(r.frames, r.reports)),
            static_cast<unsigned long long>(r.degraded), r.latency_ms.p50, r.latency_ms.p99,
            r.latency_ms.max, r.etde_ms.p50, r.etde_ms.p99, r.cpu_percent.at("etde-camera"),
            r.cpu_percent.at("etde-pose"), r.cpu_percent.at("etde-elbow"),
            r.cpu_percent.at("etde-tee"));
      }
    }
    std::printf("\n| frame hop (round trip / 2), 30 Hz | samples | p50 ms | p99 ms | max ms |\n");
    std::printf("|---|---|---|---|---|\n");
    std::printf("| etde PointCloudFrame ping-pong | %zu | %.2f | %.2f | %.2f |\n", ours.n, ours.p50,
                ours.p99, ours.max);
    std::printf("| ddsperf ping/pong KS 4915200 B | %zu | %.2f | %.2f* | %.2f |\n", ref.n, ref.p50,
                ref.p99, ref.max);
    std::printf("(* ddsperf: median over its per-second p99s)\n");
    std::printf("\nframe hop ratio etde/ddsperf (p50): %.2f (target <= 1.5)\n",
                ref.p50 > 0 ? ours.p50 / ref.p50 : 0.0);
    return 0;
  });
}
