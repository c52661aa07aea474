// etde-dds-bench: full 640x480 frames through the DDS components on localhost.
//   1. camera -> report latency p50/p99/max at each --rates (etde-camera preloading simulated
//      frames, etde-pose, etde-elbow, etde-tee as separate processes), frames lost, degraded
//      reports, CPU and page faults per component from /proc/<pid>/stat, the machine's load
//      average and CPU use meanwhile; where each frame's time went (pose and estimates received
//      here, per-frame CSV in the logs), and the camera frame writer's Cyclone statistics
//      (retransmitted bytes, WHC throttling) and dds_write times from etde-camera's --stats file;
//   2. the raw frame hop: a 4,915,200-byte etde::msg::PointCloudFrame ping-ponged between two
//      processes, against `ddsperf ping/pong` with the same payload size, the same Cyclone
//      profile, rate and scheduling, in the same run, both summarised with ddsperf's own
//      per-second statistic (SummarizeHop);
//   3. with --multihost, instead of 2: the pipeline across deploy/netns-lab's namespaces
//      (RunMultihost), against the loopback run of 1, the tether's bytes per second, and the
//      on-board latency while the tether is clean vs capped, lossy or cut (same run); with
//      --security MODE... also the whole pipeline secured in each mode, on loopback and across
//      the namespaces, then the security table of the hops (below), all in one invocation.
// --sched (default fifo:20, as deploy/etde@.service) applies to this process before any
// participant exists, so every component, the pong and ddsperf inherit it.
// Prints Markdown tables on stdout; progress on stderr.
#include <dds/ddsc/dds_loan_api.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "etde/bench/percentiles.h"
#include "etde/bench/proc_stats.h"
#include "etde/bench/soak.h"
#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/domain_claim.h"
#include "etde/dds/loopback_config.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/scheduling.h"
#include "etde/dds/shared_memory.h"
#include "etde/dds/signals.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde/process/child_process.h"
#include "etde/process/run_command.h"

namespace {

using namespace etde::dds;
using etde::bench::Percentiles;
using etde::bench::ProcStat;
using etde::bench::ReadProcStat;
using etde::bench::Summarize;
using etde::process::Spawn;
using etde::process::StopGroups;

std::string g_bin_dir;
// The malloc settings every etde process gets from RetainFreedMemory (scheduling.h), as glibc
// tunables for ddsperf: otherwise its tail measures first-touch page faults, not DDS.
std::vector<std::string> g_ddsperf_env = {
    "GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=536870912"};

// Where one frame's time went, each measured from the camera's publish_ns (taken right before
// its dds_write) to when this process received: the pose estimate (frame hop + ETDE's pose),
// the later of the EDE/TDE estimates (+ partition, work hop, EDE/TDE, result hop), the report.
struct FrameTimes {
  std::int64_t publish_ns = 0;
  double pose_ms = -1, elbow_ms = -1, tee_ms = -1, report_ms = -1, etde_ms = -1;
  bool degraded = false;
};

// What the rest of the machine was doing meanwhile: the 1-minute load average sampled once a
// second, and the share of both cores that was busy (/proc/stat, every process included).
class MachineLoad {
 public:
  MachineLoad() : busy0_(ReadCpu()) {}
  void Sample() {
    std::ifstream in("/proc/loadavg");
    double l1 = 0;
    if (in >> l1) {
      min_ = std::min(min_, l1);
      max_ = std::max(max_, l1);
      sum_ += l1;
      ++n_;
    }
  }
  std::string Describe() const {
    const auto [busy1, total1] = ReadCpu();
    const double busy =
        total1 > busy0_.second ? 100.0 * (busy1 - busy0_.first) / (total1 - busy0_.second) : 0.0;
    char line[128];
    std::snprintf(line, sizeof line, "%.2f / %.2f / %.2f (CPU busy %.0f%%)", n_ ? min_ : 0.0,
                  n_ ? sum_ / n_ : 0.0, n_ ? max_ : 0.0, busy);
    return line;
  }

 private:
  // (busy jiffies, total jiffies) over all cores.
  static std::pair<double, double> ReadCpu() {
    std::ifstream in("/proc/stat");
    std::string cpu;
    double v, busy = 0, total = 0;
    in >> cpu;
    for (int i = 0; i < 10 && (in >> v); ++i) {
      total += v;
      if (i != 3 && i != 4) busy += v;  // idle, iowait
    }
    return {busy, total};
  }
  std::pair<double, double> busy0_;
  double min_ = 1e9, max_ = 0, sum_ = 0;
  int n_ = 0;
};

struct PipelineResult {
  double rate = 0;
  std::uint64_t frames = 0, reports = 0, degraded = 0, warmup_frames = 0;
  double warmup_max_ms = 0;
  Percentiles latency_ms, etde_ms, pose_ms, estimates_ms;
  // Of the frames at or above the p99 latency: how many spent most of their time before the
  // pose arrived (camera -> ETDE), between pose and estimates, between estimates and report.
  std::size_t tail = 0, tail_in_frame_hop = 0, tail_in_work = 0, tail_in_report = 0;
  std::map<std::string, double> cpu_percent, faults_per_frame;
  std::string load;
  std::string camera_writer, camera_write_ms;  // from etde-camera's --stats file
};

// The frame writer's statistics and the dds_write times of a --stats object, as table cells.
void FormatCameraStats(const nlohmann::json& j, PipelineResult& res) {
  char text[160];
  const nlohmann::json& w = j.at("frame_writer");
  if (w.at("available").get<bool>()) {
    std::snprintf(text, sizeof text, "rexmit_bytes=%llu throttle_count=%u time_throttle_ms=%.1f",
                  w.at("rexmit_bytes").get<unsigned long long>(),
                  w.at("throttle_count").get<unsigned>(), w.at("time_throttle_ms").get<double>());
    res.camera_writer = text;
  } else {
    res.camera_writer = "statistics unavailable";
  }
  const nlohmann::json& t = j.at("dds_write_ms");
  std::snprintf(text, sizeof text, "p50=%.3f p99=%.3f max=%.3f n=%llu", t.at("p50").get<double>(),
                t.at("p99").get<double>(), t.at("max").get<double>(),
                j.at("dds_write_n").get<unsigned long long>());
  res.camera_write_ms = text;
}

// The table cells of etde-camera's --stats file: the frame writer's Cyclone statistics and the
// dds_write times ("" when the file is missing or unreadable: the camera did not finish).
void ReadCameraStats(const std::string& path, PipelineResult& res) {
  std::ifstream in(path);
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    FormatCameraStats(j, res);
  } catch (const nlohmann::json::exception& e) {
    std::fprintf(stderr, "etde-dds-bench: %s: %s\n", path.c_str(), e.what());
  }
}

PipelineResult RunPipeline(int domain, double rate, std::uint64_t frames, double warmup_s,
                           const std::string& logs, const std::string& scenario,
                           const std::string& shm_frames) {
  PipelineResult res;
  res.rate = rate;
  res.frames = frames;
  res.warmup_frames = static_cast<std::uint64_t>(std::lround(warmup_s * rate));
  const std::string rate_set = "camera.rate_hz=" + std::to_string(rate);
  const std::vector<std::string> common = {"--domain", std::to_string(domain), "--set", rate_set};
  std::map<std::string, pid_t> children;  // by executable name
  const auto start = [&](const std::string& exe, const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {g_bin_dir + "/" + exe};
    argv.insert(argv.end(), common.begin(), common.end());
    argv.insert(argv.end(), extra.begin(), extra.end());
    children[exe] = Spawn({.argv = argv,
                           .log = logs + "/" + exe + ".log",
                           .env = {},
                           .netns = {},
                           .in_child = nullptr});
  };
  for (const char* exe : {"etde-pose", "etde-elbow", "etde-tee"}) start(exe, {});
  Participant participant(domain, 1.0 / rate);
  const dds_entity_t reader = participant.CreateReader(Topic::kReport);
  // Small topics only (never the 4.9 MB frames, which would add a second frame reader).
  const dds_entity_t pose_reader = participant.CreateReader(Topic::kPose);
  const dds_entity_t elbow_reader = participant.CreateReader(Topic::kElbowEstimate);
  const dds_entity_t tee_reader = participant.CreateReader(Topic::kTeeEstimate);
  ReaderWaitSet waitset(participant.handle(), {reader, pose_reader, elbow_reader, tee_reader});
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  // 64 preloaded frames approaching the elbow (every path busy), cycled.
  start("etde-camera", {"--scenario", scenario, "--from", "4.6", "--preload", "64", "--rate",
                        std::to_string(rate), "--count", std::to_string(frames), "--stats",
                        logs + "/etde-camera-stats.json", "--shm-frames", shm_frames});

  etde_msg_FrameReport msg{};
  etde_msg_PoseEstimate pose_msg{};
  etde_msg_ElbowEstimate elbow_msg{};
  etde_msg_TeeEstimate tee_msg{};
  dds_sample_info_t info;
  std::vector<double> latency, etde;
  std::set<std::uint64_t> seen;
  // Receive times (CLOCK_REALTIME) of the pose and estimates, by frame index; matched with the
  // report's publish_ns afterwards (pose and estimates arrive before their report).
  std::map<std::uint64_t, std::int64_t> pose_rx, elbow_rx, tee_rx;
  std::map<std::uint64_t, FrameTimes> times;
  std::map<std::string, ProcStat> stat0;
  std::unique_ptr<MachineLoad> load;
  std::int64_t t0 = 0, next_load_sample = 0;
  std::int64_t last = MonotonicNs();
  const double budget_s = static_cast<double>(frames) / rate + 90.0;  // + preload time
  const std::int64_t give_up = MonotonicNs() + static_cast<std::int64_t>(budget_s * 1e9);
  while (!StopRequested() && MonotonicNs() < give_up) {
    waitset.Wait(DDS_MSECS(100));
    while (TakeNext(pose_reader, &pose_msg, info)) {
      if (info.valid_data) pose_rx.emplace(pose_msg.frame_index, RealtimeNs());
    }
    while (TakeNext(elbow_reader, &elbow_msg, info)) {
      if (info.valid_data) elbow_rx.emplace(elbow_msg.frame_index, RealtimeNs());
    }
    while (TakeNext(tee_reader, &tee_msg, info)) {
      if (info.valid_data) tee_rx.emplace(tee_msg.frame_index, RealtimeNs());
    }
    while (TakeNext(reader, &msg, info)) {
      if (!info.valid_data) continue;
      const std::int64_t now_rt = RealtimeNs();
      if (t0 == 0) {
        t0 = MonotonicNs();
        for (const auto& [name, pid] : children) stat0[name] = ReadProcStat(pid);
        load = std::make_unique<MachineLoad>();
      }
      last = MonotonicNs();
      if (!seen.insert(msg.frame_index).second) continue;
      FrameTimes& ft = times[msg.frame_index];
      ft.publish_ns = msg.publish_ns;
      ft.report_ms = static_cast<double>(now_rt - msg.publish_ns) * 1e-6;
      ft.etde_ms = static_cast<double>(msg.report_ns - msg.publish_ns) * 1e-6;
      ft.degraded = msg.degraded;
      if (seen.size() % 300 == 0) {
        std::fprintf(stderr, "\r  %.0f Hz: %zu/%llu reports", rate, seen.size(),
                     static_cast<unsigned long long>(frames));
      }
    }
    if (load && MonotonicNs() >= next_load_sample) {
      load->Sample();
      next_load_sample = MonotonicNs() + 1000000000;
    }
    if (seen.size() >= frames) break;
    if (t0 != 0 && MonotonicNs() - last > 3000000000LL) break;  // camera done, rest lost
  }
  const double wall = static_cast<double>(last - t0) * 1e-9;
  std::vector<pid_t> pids;
  for (const auto& [name, pid] : children) {
    pids.push_back(pid);
    const ProcStat now = ReadProcStat(pid), before = stat0[name];
    res.cpu_percent[name] = wall > 0 ? 100.0 * (now.cpu_s - before.cpu_s) / wall : 0;
    res.faults_per_frame[name] =
        seen.empty() ? 0 : static_cast<double>(now.faults - before.faults) / seen.size();
  }
  if (load) res.load = load->Describe();
  std::fprintf(stderr, "\n");
  dds_sample_free(&msg, &etde_msg_FrameReport_desc, DDS_FREE_CONTENTS);
  StopGroups(pids, 5.0);
  res.reports = seen.size();
  ReadCameraStats(logs + "/etde-camera-stats.json", res);

  // Per-frame breakdown: a CSV for inspection, the statistics past the warm-up, and the tail
  // attribution.
  const auto ms_since = [](std::int64_t rx, std::int64_t pub) {
    return static_cast<double>(rx - pub) * 1e-6;
  };
  std::vector<double> pose_v, est_v;
  char csv_name[64];
  std::snprintf(csv_name, sizeof csv_name, "/latency_%.0fHz.csv", rate);
  std::ofstream csv(logs + csv_name);
  csv << "frame,publish_ns,pose_ms,elbow_ms,tee_ms,etde_report_ms,report_ms,degraded\n";
  for (auto& [index, ft] : times) {
    if (auto it = pose_rx.find(index); it != pose_rx.end())
      ft.pose_ms = ms_since(it->second, ft.publish_ns);
    if (auto it = elbow_rx.find(index); it != elbow_rx.end())
      ft.elbow_ms = ms_since(it->second, ft.publish_ns);
    if (auto it = tee_rx.find(index); it != tee_rx.end())
      ft.tee_ms = ms_since(it->second, ft.publish_ns);
    csv << index << ',' << ft.publish_ns << ',' << ft.pose_ms << ',' << ft.elbow_ms << ','
        << ft.tee_ms << ',' << ft.etde_ms << ',' << ft.report_ms << ',' << ft.degraded << '\n';
    if (index < res.warmup_frames) {
      res.warmup_max_ms = std::max(res.warmup_max_ms, ft.report_ms);
      continue;
    }
    latency.push_back(ft.report_ms);
    etde.push_back(ft.etde_ms);
    res.degraded += ft.degraded;
    if (ft.pose_ms >= 0) pose_v.push_back(ft.pose_ms);
    if (ft.elbow_ms >= 0 && ft.tee_ms >= 0) est_v.push_back(std::max(ft.elbow_ms, ft.tee_ms));
  }
  res.latency_ms = Summarize(latency);
  res.etde_ms = Summarize(etde);
  res.pose_ms = Summarize(pose_v);
  res.estimates_ms = Summarize(est_v);
  for (const auto& [index, ft] : times) {
    if (index < res.warmup_frames || ft.report_ms < res.latency_ms.p99) continue;
    ++res.tail;
    const double hop = ft.pose_ms >= 0 ? ft.pose_ms : ft.report_ms;
    const double est =
        (ft.elbow_ms >= 0 && ft.tee_ms >= 0) ? std::max(ft.elbow_ms, ft.tee_ms) : hop;
    const double work = std::max(0.0, est - hop);
    const double report = std::max(0.0, ft.report_ms - std::max(hop, est));
    if (hop >= work && hop >= report) {
      ++res.tail_in_frame_hop;
    } else if (work >= report) {
      ++res.tail_in_work;
    } else {
      ++res.tail_in_report;
    }
  }
  return res;
}

// The hop's two topics with the QoS of the payload's topic (infinite deadline: a ping-pong is
// not a stream): a 640x480 PointCloudFrame on etde/bench/ping|pong (the frame topic's QoS), or a
// FrameReport on etde/bench/report_ping|report_pong (the report topic's). The ping side writes
// "ping" and reads "pong"; the pong side the other way round.
enum class HopSide { kPing, kPong };
enum class HopPayload { kFrame, kReport, kFrameShm };
struct HopEndpoints {
  dds_entity_t reader;
  dds_entity_t writer;
};
// With kFrameShm a 640x480 PointCloudFrameShm on etde/bench/shm_ping|shm_pong (etde/frame/shm's
// QoS), written into loaned chunks and read in place, as etde-camera and etde-pose do.
HopEndpoints CreateHopEndpoints(Participant& participant, HopSide side, HopPayload payload) {
  const bool frame = payload == HopPayload::kFrame;
  const bool shm = payload == HopPayload::kFrameShm;
  dds_qos_t* qos = MakeQos(frame ? Topic::kFrame : shm ? Topic::kFrameShm : Topic::kReport, 0.1);
  dds_qset_deadline(qos, DDS_INFINITY);
  const auto topic = [&](const char* name) {
    return Check(dds_create_topic(participant.handle(),
                                  frame ? &etde_msg_PointCloudFrame_desc
                                  : shm ? &etde_msg_PointCloudFrameShm_desc
                                        : &etde_msg_FrameReport_desc,
                                  name, qos, nullptr),
                 name);
  };
  const dds_entity_t ping_t = topic(frame ? "etde/bench/ping"
                                    : shm ? "etde/bench/shm_ping"
                                          : "etde/bench/report_ping");
  const dds_entity_t pong_t = topic(frame ? "etde/bench/pong"
                                    : shm ? "etde/bench/shm_pong"
                                          : "etde/bench/report_pong");
  const bool ping = side == HopSide::kPing;
  const HopEndpoints endpoints{
      Check(dds_create_reader(participant.handle(), ping ? pong_t : ping_t, qos, nullptr),
            "hop reader"),
      Check(dds_create_writer(participant.handle(), ping ? ping_t : pong_t, qos, nullptr),
            "hop writer")};
  dds_delete_qos(qos);
  return endpoints;
}

// Takes one PointCloudFrameShm sample of `reader` in place (its chunk) and, with `echo`, writes
// its header and points into a loaned chunk of `echo` (the one copy a frame's writer makes).
// Returns the sample's frame index, or -1 when there was none.
std::int64_t TakeShmFrame(dds_entity_t reader, dds_entity_t echo) {
  ddsi_serdata* sd = nullptr;
  dds_sample_info_t info;
  if (Check(dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE), "taking a frame") <= 0) return -1;
  std::int64_t index = -2;
  if (info.valid_data && sd->iox_chunk != nullptr) {
    const auto& in = *static_cast<const etde_msg_PointCloudFrameShm*>(sd->iox_chunk);
    index = static_cast<std::int64_t>(in.frame_index);
    void* chunk = nullptr;
    if (echo != 0 && dds_loan_sample(echo, &chunk) == DDS_RETCODE_OK) {
      auto& out = *static_cast<etde_msg_PointCloudFrameShm*>(chunk);
      const FrameSampleView v = ViewOf(in);
      std::memcpy(&out, &in, offsetof(etde_msg_PointCloudFrameShm, xyzi));
      std::memcpy(out.xyzi, v.xyzi, v.xyzi_length * sizeof(float));
      dds_write(echo, chunk);
    }
  }
  ddsi_serdata_unref(sd);
  return index;
}
bool EchoShmFrame(dds_entity_t reader, dds_entity_t writer) {
  return TakeShmFrame(reader, writer) != -1;
}

// Pong side of a hop: echoes every ping sample back.
int RunPong(int domain, HopPayload payload) {
  InstallStopHandlers();
  Participant participant(domain, 0.1);
  const auto [reader, writer] = CreateHopEndpoints(participant, HopSide::kPong, payload);
  ReaderWaitSet waitset(participant.handle(), {reader});
  etde_msg_PointCloudFrame frame{};
  etde_msg_FrameReport report{};
  void* msg = payload == HopPayload::kFrame ? static_cast<void*>(&frame) : &report;
  dds_sample_info_t info;
  while (!StopRequested()) {
    waitset.Wait(DDS_MSECS(100));
    if (payload == HopPayload::kFrameShm) {
      while (EchoShmFrame(reader, writer)) {
      }
      continue;
    }
    while (TakeNext(reader, msg, info)) {
      if (info.valid_data) dds_write(writer, msg);
    }
  }
  dds_sample_free(&frame, &etde_msg_PointCloudFrame_desc, DDS_FREE_CONTENTS);
  return 0;
}

// One-hop latencies of a ping-pong, summarised exactly as ddsperf summarises its own: per 1 s
// window (the first one, discovery and warm-up, dropped) p50 = raw[n - (n+1)/2] and
// p99 = raw[n - (n+99)/100] of the sorted window (ddsperf.c, print_stats); then the median of the
// per-window values, the mean over all samples and the largest. At 30 Hz a window holds 30
// samples, so its "p99" is its largest sample: the median of the per-window p99s is a typical
// one-second worst case, NOT the p99 over all samples (given separately for our hop, which has
// the raw samples; ddsperf prints only its per-second lines).
struct HopStats {
  std::size_t n = 0, windows = 0;
  double mean = 0, median_window_p50 = 0, median_window_p99 = 0, max = 0;
  Percentiles pooled;  // over all samples (ours only)
  std::string load;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// `samples`: (window index, one-hop ms).
HopStats SummarizeHop(const std::vector<std::pair<int, double>>& samples) {
  HopStats h;
  std::map<int, std::vector<double>> windows;
  std::vector<double> all;
  for (const auto& [w, ms] : samples) {
    if (w == 0) continue;
    windows[w].push_back(ms);
    all.push_back(ms);
  }
  std::vector<double> p50s, p99s;
  for (auto& [w, v] : windows) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    p50s.push_back(v[n - (n + 1) / 2]);
    p99s.push_back(v[n - (n + 99) / 100]);
  }
  h.n = all.size();
  h.windows = windows.size();
  h.median_window_p50 = Median(p50s);
  h.median_window_p99 = Median(p99s);
  for (double ms : all) h.mean += ms / static_cast<double>(all.size());
  h.pooled = Summarize(all);
  h.max = h.pooled.max;
  return h;
}

HopStats RunHop(int domain, double rate, int samples, const std::string& self,
                const std::string& logs, HopPayload payload = HopPayload::kFrame) {
  std::vector<std::string> pong_argv = {self, "--pong", "--domain", std::to_string(domain)};
  if (payload == HopPayload::kReport) pong_argv.push_back("--pong-report");
  if (payload == HopPayload::kFrameShm) pong_argv.push_back("--pong-shm");
  const bool shm_payload = payload == HopPayload::kFrameShm;
  const bool frame_payload = payload == HopPayload::kFrame;
  const pid_t pong = Spawn(
      {.argv = pong_argv, .log = logs + "/pong.log", .env = {}, .netns = {}, .in_child = nullptr});
  std::vector<std::pair<int, double>> hops;
  MachineLoad load;
  {
    Participant participant(domain, 0.1);
    const auto [reader, writer] = CreateHopEndpoints(participant, HopSide::kPing, payload);
    ReaderWaitSet waitset(participant.handle(), {reader});
    WaitForReaders(writer, 1, 20.0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    etde::Frame frame;
    frame.width = 640;
    frame.height = 480;
    frame.points.assign(640 * 480, etde::PointXYZI{1.0f, 0.5f, 0.25f, 100.0f});
    etde_msg_PointCloudFrame out{}, in{};
    etde_msg_FrameReport report_out{}, report_in{};
    dds_sample_info_t info;
    const auto period = static_cast<std::int64_t>(1e9 / rate);
    const int per_window = std::max(1, static_cast<int>(std::lround(rate)));
    const std::int64_t start = MonotonicNs();
    // One warm-up window (dropped, as ddsperf drops its first second) plus `samples`.
    for (int i = 0; i < samples + per_window && !StopRequested(); ++i) {
      SleepUntilMonotonicNs(start + i * period);
      if (i % per_window == 0) load.Sample();
      frame.meta.index = static_cast<std::uint64_t>(i);
      const std::int64_t t = MonotonicNs();
      if (shm_payload) {
        void* chunk = nullptr;
        if (dds_loan_sample(writer, &chunk) == DDS_RETCODE_OK) {
          FrameToShmWire(frame, "bench", t, *static_cast<etde_msg_PointCloudFrameShm*>(chunk));
          dds_write(writer, chunk);
        }
      } else if (frame_payload) {
        FrameToWire(frame, "bench", t, out);
        dds_write(writer, &out);
      } else {
        report_out.frame_index = frame.meta.index;
        report_out.publish_ns = t;
        dds_write(writer, &report_out);
      }
      const std::int64_t until = t + 1000000000;
      bool got = false;
      while (!got && MonotonicNs() < until) {
        waitset.Wait(DDS_MSECS(50));
        if (shm_payload) {
          for (std::int64_t got_index; (got_index = TakeShmFrame(reader, 0)) != -1;)
            if (got_index == static_cast<std::int64_t>(frame.meta.index)) got = true;
        } else if (frame_payload) {
          while (TakeNext(reader, &in, info))
            if (info.valid_data && in.frame_index == frame.meta.index) got = true;
        } else {
          while (TakeNext(reader, &report_in, info))
            if (info.valid_data && report_in.frame_index == frame.meta.index) got = true;
        }
      }
      // One hop = half the round trip, as ddsperf reports it (ddsperf.c, process_pong).
      if (got)
        hops.emplace_back(i / per_window, 0.5 * static_cast<double>(MonotonicNs() - t) * 1e-6);
    }
    dds_sample_free(&in, &etde_msg_PointCloudFrame_desc, DDS_FREE_CONTENTS);
  }
  StopGroups({pong}, 5.0);
  HopStats h = SummarizeHop(hops);
  h.load = load.Describe();
  return h;
}

// ddsperf ping/pong, same payload, rate, domain, Cyclone profile, scheduling (both processes
// inherit ours) and malloc settings; per-second lines "... size 4915200 mean X us min X us 50% X us
// 90% X us 99% X us max X us cnt N", already one hop: (receive time - ping time) / 2 (ddsperf.c,
// process_pong).
// With `shm` both run with -L: ddsperf's readers otherwise ignore local writers, which Cyclone
// 0.10 serves over the network only; the ping process then also answers its own pings, and only
// the other process's pong lines are summarised.
HopStats RunDdsperf(int domain, double rate, int seconds, const std::string& logs,
                    bool shm = false) {
  const std::string d = std::to_string(domain);
  const std::vector<std::string>& env = g_ddsperf_env;
  std::vector<std::string> pong_argv = {"/usr/bin/ddsperf",          "-i",  d, "-D",
                                        std::to_string(seconds + 4), "pong"};
  std::vector<std::string> ping_argv = {"/usr/bin/ddsperf",
                                        "-i",
                                        d,
                                        "-D",
                                        std::to_string(seconds),
                                        "ping",
                                        std::to_string(static_cast<int>(rate)) + "Hz",
                                        "size",
                                        "4915200"};
  if (shm) {
    pong_argv.insert(pong_argv.begin() + 1, "-L");
    ping_argv.insert(ping_argv.begin() + 1, "-L");
  }
  const pid_t pong = Spawn({.argv = pong_argv,
                            .log = logs + "/ddsperf-pong.log",
                            .env = env,
                            .netns = {},
                            .in_child = nullptr});
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  MachineLoad load;
  const pid_t ping = Spawn({.argv = ping_argv,
                            .log = logs + "/ddsperf-ping.log",
                            .env = env,
                            .netns = {},
                            .in_child = nullptr});
  int ping_exit = etde::process::kStillRunning;
  while ((ping_exit = etde::process::WaitExit(ping, 0.0)) == etde::process::kStillRunning) {
    load.Sample();
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  }
  StopGroups({pong}, 5.0);
  HopStats h;
  std::ifstream in(logs + "/ddsperf-ping.log");
  const std::regex line(
      R"(vm:([0-9]+) size 4915200 mean ([0-9.]+)us min ([0-9.]+)us 50% ([0-9.]+)us 90% ([0-9.]+)us 99% ([0-9.]+)us max ([0-9.]+)us cnt ([0-9]+))");
  const std::string self = std::to_string(ping);
  std::string s;
  std::vector<double> p50s, p99s;
  double sum = 0;
  bool first = true;
  while (std::getline(in, s)) {
    std::smatch m;
    if (!std::regex_search(s, m, line) || m[1] == self) continue;
    if (first) {  // the first second includes discovery and warm-up
      first = false;
      continue;
    }
    const double cnt = std::stod(m[8]);
    p50s.push_back(std::stod(m[4]) * 1e-3);
    p99s.push_back(std::stod(m[6]) * 1e-3);
    h.max = std::max(h.max, std::stod(m[7]) * 1e-3);
    sum += std::stod(m[2]) * 1e-3 * cnt;
    h.n += static_cast<std::size_t>(cnt);
  }
  h.windows = p50s.size();
  h.median_window_p50 = Median(p50s);
  h.median_window_p99 = Median(p99s);
  h.mean = h.n > 0 ? sum / static_cast<double>(h.n) : 0;
  h.load = load.Describe();
  if (ping_exit != 0)
    std::fprintf(stderr, "etde-dds-bench: ddsperf ping failed (exit %d; see its log)\n", ping_exit);
  return h;
}

// --multihost: the same pipeline split over deploy/netns-lab's namespaces with the profiles
// etde-deploy makes from deploy/lab/hosts.yaml (pig-main: camera, pose, tether relay; pig-aux:
// elbow, tee; surface: monitor), measured by an etde-monitor in pig-main (on-board reports) and
// one on the surface (through the relay and the tether), with the tether's bytes per second;
// or, for the secured comparison, every component on loopback with one monitor. With `pki`
// every process runs under its own identity of that PKI (make-pki.sh; the monitors under
// "monitor"). With `impair` the tether alternates clean and impaired 3 s windows (capped at
// 2 Mbit/s and dropping 5 %, ABBA order) and is cut for 5 s once, and the on-board latencies
// are also summarised per kind of window.
struct MultihostResult {
  double rate = 0;
  std::uint64_t frames = 0, onboard_reports = 0, surface_reports = 0, degraded = 0;
  Percentiles onboard_ms, surface_ms;
  Percentiles clean_ms, impaired_ms;  // with `impair`: on-board, by the tether's state
  double tether_tx_bytes_s = 0, tether_rx_bytes_s = 0, onboard_tx_bytes_s = 0;
  std::string load;
  std::string error;
};

// The lab of this run; removed on every way out of the function that made it.
class BenchLab {
 public:
  explicit BenchLab(const std::string& logs)
      : prefix_("etde-bench" + std::to_string(getpid()) + "-"), logs_(logs) {
    up_ = Lab("up") == 0;
  }
  ~BenchLab() {
    if (up_) Lab("down");
  }
  BenchLab(const BenchLab&) = delete;
  BenchLab& operator=(const BenchLab&) = delete;
  bool up() const { return up_; }
  std::string Ns(const std::string& host) const { return prefix_ + host; }
  int Lab(const std::string& args) const {
    return std::system((std::string(ETDE_SOURCE_DIR) + "/deploy/netns-lab --prefix " + prefix_ +
                        " " + args + " >>" + logs_ + "/lab.log 2>&1")
                           .c_str());
  }
  // pig-main's transmitted (tx) or received (rx) bytes on `iface`.
  std::uint64_t Bytes(const std::string& iface, bool tx) const {
    const std::string cmd = std::string(ETDE_SOURCE_DIR) + "/deploy/netns-lab --prefix " + prefix_ +
                            " bytes pig-main " + iface + " 2>>" + logs_ + "/lab.log";
    std::uint64_t rx = 0, txb = 0;
    std::istringstream(etde::process::RunCommand(cmd).out) >> rx >> txb;
    return tx ? txb : rx;
  }

 private:
  std::string prefix_, logs_;
  bool up_ = false;
};

// camera -> report latencies (ms) of a monitor's --reports file, past `warmup` frames; with
// `windows` ([from, to) CLOCK_REALTIME ns of receipt, impaired or not) also per kind of window.
struct TetherWindow {
  std::int64_t from = 0, to = 0;
  bool impaired = false;
};
Percentiles MonitorLatencies(const std::string& path, std::uint64_t warmup, std::uint64_t* n,
                             std::uint64_t* degraded, const std::vector<TetherWindow>& windows = {},
                             Percentiles* clean = nullptr, Percentiles* impaired = nullptr) {
  std::ifstream in(path);
  std::string line;
  std::vector<double> v, v_clean, v_impaired;
  const std::regex frame_re(R"("frame":([0-9]+))"), lat_re(R"("latency_ms":([-0-9.e+]+))"),
      rx_re(R"("received_ns":([0-9]+))");
  while (std::getline(in, line)) {
    std::smatch f, l, rx;
    if (!std::regex_search(line, f, frame_re) || !std::regex_search(line, l, lat_re)) continue;
    ++*n;
    if (std::stoull(f[1]) < warmup) continue;
    if (degraded != nullptr) *degraded += line.find("\"degraded\":true") != std::string::npos;
    const double ms = std::stod(l[1]);
    v.push_back(ms);
    if (windows.empty() || !std::regex_search(line, rx, rx_re)) continue;
    const std::int64_t t = std::stoll(rx[1]);
    for (const TetherWindow& w : windows) {
      if (t >= w.from && t < w.to) (w.impaired ? v_impaired : v_clean).push_back(ms);
    }
  }
  if (clean != nullptr) *clean = Summarize(v_clean);
  if (impaired != nullptr) *impaired = Summarize(v_impaired);
  return Summarize(v);
}

MultihostResult RunMultihost(int domain, double rate, std::uint64_t frames, double warmup_s,
                             const std::string& logs, const std::string& scenario, bool namespaces,
                             const std::string& pki, bool impair, const std::string& loopback_uri) {
  MultihostResult res;
  res.rate = rate;
  res.frames = frames;
  if (namespaces && geteuid() != 0) {
    res.error = "--multihost needs root (network namespaces)";
    return res;
  }
  const std::string profiles = logs + "/profiles";
  if (namespaces &&
      std::system((g_bin_dir + "/etde-deploy " + ETDE_SOURCE_DIR + "/deploy/lab/hosts.yaml --out " +
                   profiles + " >" + logs + "/deploy.log 2>&1")
                      .c_str()) != 0) {
    res.error = "etde-deploy failed, see " + logs + "/deploy.log";
    return res;
  }
  std::unique_ptr<BenchLab> lab;
  if (namespaces) {
    lab = std::make_unique<BenchLab>(logs);
    if (!lab->up()) {
      res.error = "netns-lab up failed, see " + logs + "/lab.log";
      return res;
    }
  }
  DomainClaim tether_claim(domain + 1);  // the next free id: the surface's tether domain
  const int tether_domain = tether_claim.id();
  const std::string rate_set = "camera.rate_hz=" + std::to_string(rate);
  // Logs per path and PKI (logs/pki-MODE): mh-pki-sign-..., lo-...
  const std::string tag = std::string(namespaces ? "mh" : "lo") +
                          (pki.empty() ? "" : "-" + pki.substr(pki.rfind('/') + 1));
  // The identity of a component: its name without "etde-" (make-pki.sh's identities).
  const auto security = [&](const std::string& exe) {
    return pki.empty() ? std::string()
                       : ",file://" + pki + "/" + exe.substr(5) + "/cyclonedds-security.xml";
  };
  std::vector<pid_t> children;
  // Each child through `ip netns exec` (it execs the command: the pid and group are the
  // component's, and it inherits our scheduling), or directly on loopback.
  const auto start = [&](const std::string& host, const std::string& network,
                         const std::string& exe, std::vector<std::string> args) {
    const int d = network == "tether" ? tether_domain : domain;
    std::vector<std::string> argv = {g_bin_dir + "/" + exe, "--domain", std::to_string(d), "--set",
                                     rate_set};
    argv.insert(argv.end(), args.begin(), args.end());
    const std::string uri =
        (namespaces ? "file://" + profiles + "/" + host + "-" + network + ".xml" : loopback_uri) +
        security(exe);
    const std::string log = logs + "/" + tag + "-" + host + "-" + exe + ".log";
    if (namespaces) {
      argv.insert(argv.begin(), {"netns", "exec", lab->Ns(host)});
      argv.insert(argv.begin(), "/usr/sbin/ip");
    }
    children.push_back(Spawn({.argv = argv,
                              .log = log,
                              .env = {"CYCLONEDDS_URI=" + uri},
                              .netns = {},
                              .in_child = nullptr}));
  };
  const std::string onboard_json = logs + "/" + tag + "-onboard-reports.jsonl";
  const std::string surface_json = logs + "/" + tag + "-surface-reports.jsonl";
  start("pig-aux", "onboard", "etde-elbow", {});
  start("pig-aux", "onboard", "etde-tee", {});
  start("pig-main", "onboard", "etde-pose", {});
  if (namespaces) {
    start(
        "pig-main", "onboard", "etde-tether",
        {"--tether-config", "file://" + profiles + "/pig-main-tether.xml" + security("etde-tether"),
         "--tether-domain", std::to_string(tether_domain)});
  }
  start("pig-main", "onboard", "etde-monitor", {"--plain", "--reports", onboard_json});
  if (namespaces) {
    start("surface", "tether", "etde-monitor", {"--plain", "--reports", surface_json});
  }
  // Discovery over both links (and, secured, the authentication handshakes).
  std::this_thread::sleep_for(std::chrono::milliseconds(pki.empty() ? 4000 : 7000));
  const auto bytes = [&](const char* iface, bool tx) {
    return namespaces ? lab->Bytes(iface, tx) : 0;
  };
  const std::uint64_t tx0 = bytes("tether0", true), rx0 = bytes("tether0", false);
  const std::uint64_t ob0 = bytes("onboard0", true);
  MachineLoad load;
  const std::int64_t t0 = MonotonicNs();
  start("pig-main", "onboard", "etde-camera",
        {"--scenario", scenario, "--from", "4.6", "--preload", "64", "--rate", std::to_string(rate),
         "--count", std::to_string(frames), "--wait-readers", "1"});
  const pid_t camera = children.back();
  bool camera_running = true;
  const double budget_s = static_cast<double>(frames) / rate + 120.0;
  // The tether's windows (with `impair`): from when the first report can arrive, 3 s each,
  // clean, impaired, impaired, clean, ...; the cut once in the middle, paired with a clean
  // window as long.
  std::vector<TetherWindow> windows;
  const double run_s = static_cast<double>(frames) / rate;
  const int n_windows = impair ? 2 * std::max(1, static_cast<int>((run_s - 12.0) / 6.0)) : 0;
  int window = 0;
  bool cut_done = false;
  std::int64_t window_end = 0;
  while ((camera_running = etde::process::WaitExit(camera, 0.0) == etde::process::kStillRunning) &&
         static_cast<double>(MonotonicNs() - t0) * 1e-9 < budget_s && !StopRequested()) {
    load.Sample();
    if (impair && window < n_windows && std::ifstream(onboard_json).peek() != EOF &&
        MonotonicNs() >= window_end) {
      if (!windows.empty()) windows.back().to = RealtimeNs();
      if (!cut_done && window >= n_windows / 2 && window % 2 == 0) {
        // Capped and lossy, then cut for 5 s: impaired; then 5 s clean.
        lab->Lab("tether cap 2000");
        lab->Lab("tether loss 5");
        TetherWindow w{RealtimeNs(), 0, true};
        lab->Lab("tether cut");
        std::this_thread::sleep_for(std::chrono::milliseconds(5000));
        lab->Lab("tether restore");
        w.to = RealtimeNs();
        windows.push_back(w);
        lab->Lab("tether clear");
        TetherWindow c{RealtimeNs(), 0, false};
        std::this_thread::sleep_for(std::chrono::milliseconds(5000));
        c.to = RealtimeNs();
        windows.push_back(c);
        cut_done = true;
        continue;
      }
      const bool impaired = ((window + 1) / 2) % 2 == 1;
      if (impaired) {
        lab->Lab("tether cap 2000");
        lab->Lab("tether loss 5");
      } else {
        lab->Lab("tether clear");
      }
      windows.push_back({RealtimeNs(), INT64_MAX, impaired});
      window_end = MonotonicNs() + 3000000000LL;
      ++window;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(impair ? 100 : 1000));
  }
  if (!windows.empty() && windows.back().to == INT64_MAX) windows.back().to = RealtimeNs();
  if (impair) lab->Lab("tether clear");
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // the last reports
  const double wall = static_cast<double>(MonotonicNs() - t0) * 1e-9;
  const std::uint64_t tx1 = bytes("tether0", true), rx1 = bytes("tether0", false);
  const std::uint64_t ob1 = bytes("onboard0", true);
  // The camera was reaped above when it exited (or is still running: stopped with the rest).
  if (!camera_running || etde::process::WaitExit(camera, 0.0) != etde::process::kStillRunning)
    children.pop_back();
  StopGroups(children, 5.0);
  res.tether_tx_bytes_s = static_cast<double>(tx1 - tx0) / wall;
  res.tether_rx_bytes_s = static_cast<double>(rx1 - rx0) / wall;
  res.onboard_tx_bytes_s = static_cast<double>(ob1 - ob0) / wall;
  const auto warmup = static_cast<std::uint64_t>(std::lround(warmup_s * rate));
  res.onboard_ms = MonitorLatencies(onboard_json, warmup, &res.onboard_reports, &res.degraded,
                                    windows, &res.clean_ms, &res.impaired_ms);
  if (namespaces) {
    res.surface_ms = MonitorLatencies(surface_json, warmup, &res.surface_reports, nullptr);
  }
  res.load = load.Describe();
  return res;
}

// One --transport's measurements: the pipeline per rate and the frame hop against ddsperf.
struct TransportRun {
  std::string transport;
  std::vector<PipelineResult> results;
  HopStats ours, ref;
};

// A RouDi with deploy/roudi.toml for the shm runs, answering when this returns. It stays up
// until the bench has exited: RouDi sends SIGTERM to every process still registered with it
// when it stops, and this process stays registered (Cyclone keeps its iceoryx runtime until
// exit), so a shell beside it stops it then. iceoryx 2.0's RouDi is one per machine: an
// already running one is used as it is, with a warning.
void StartRoudi(const std::string& logs) {
  if (RoudiReachable()) {
    std::fprintf(stderr, "warning: a RouDi is already running; measuring with its pools\n");
    return;
  }
  const std::vector<std::string> argv =
      RoudiUntilExitArgv(std::string(ETDE_SOURCE_DIR) + "/deploy/roudi.toml", getpid());
  Spawn({.argv = argv, .log = logs + "/roudi.log", .env = {}, .netns = {}, .in_child = nullptr});
  for (int i = 0; i < 500 && !RoudiReachable(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!RoudiReachable())
    throw etde::io::IoError("iox-roudi did not come up; see " + logs + "/roudi.log");
}

// udp against shm, same run: latency, loss, CPU per frame of the frame path's two processes
// (camera + ETDE, whose CPU is the frame's transport plus ETDE's estimation, the same work on
// both), and the frame hop's ratio to ddsperf on the same transport.
void PrintTransportComparison(const std::vector<TransportRun>& runs) {
  const TransportRun* udp = nullptr;
  std::vector<const TransportRun*> others;
  for (const TransportRun& r : runs) {
    if (r.transport == "udp") {
      udp = &r;
    } else {
      others.push_back(&r);
    }
  }
  if (udp == nullptr || others.empty()) return;
  std::printf(
      "\n## Shared memory against loopback UDP (udp), same run\n\n"
      "CPU ms per frame: CPU %% of a core / 100 x 1000 / rate, from /proc/<pid>/stat over the "
      "measured frames; camera + pose is the frame path (pose includes its ~0.3 ms of "
      "estimation per frame on every transport).\n\n"
      "| rate | transport | camera->report p50 / p99 ms | ... udp | lost / udp | CPU ms/frame "
      "camera + pose | ... udp | / udp | camera alone / udp |\n"
      "|---|---|---|---|---|---|---|---|---|\n");
  const auto per_frame = [](const PipelineResult& r, const char* exe) {
    return r.cpu_percent.at(exe) / 100.0 * 1000.0 / r.rate;
  };
  for (std::size_t i = 0; i < udp->results.size(); ++i) {
    for (const TransportRun* shm : others) {
      if (i >= shm->results.size()) continue;
      const PipelineResult& u = udp->results[i];
      const PipelineResult& m = shm->results[i];
      const double cu = per_frame(u, "etde-camera") + per_frame(u, "etde-pose");
      const double cm = per_frame(m, "etde-camera") + per_frame(m, "etde-pose");
      const double camu = per_frame(u, "etde-camera"), camm = per_frame(m, "etde-camera");
      std::printf(
          "| %.0f Hz | %s | %.2f / %.2f | %.2f / %.2f | %llu / %llu | %.2f | %.2f | %.2f | %.2f "
          "|\n",
          u.rate, shm->transport.c_str(), m.latency_ms.p50, m.latency_ms.p99, u.latency_ms.p50,
          u.latency_ms.p99,
          static_cast<unsigned long long>(m.frames - std::min(m.frames, m.reports)),
          static_cast<unsigned long long>(u.frames - std::min(u.frames, u.reports)), cm, cu,
          cu > 0 ? cm / cu : 0.0, camu > 0 ? camm / camu : 0.0);
    }
  }
  std::printf(
      "\n| frame hop | etde mean / median window p50 / p99 ms | ddsperf mean / median window "
      "p50 / p99 ms | ratio etde/ddsperf median window p50 |\n|---|---|---|---|\n");
  std::vector<const TransportRun*> all = {udp};
  all.insert(all.end(), others.begin(), others.end());
  for (const TransportRun* r : all) {
    std::printf(
        "| %s | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | %.2f |\n", r->transport.c_str(),
        r->ours.mean, r->ours.median_window_p50, r->ours.median_window_p99, r->ref.mean,
        r->ref.median_window_p50, r->ref.median_window_p99,
        r->ref.median_window_p50 > 0 ? r->ours.median_window_p50 / r->ref.median_window_p50 : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-dds-bench: DDS latency, loss and CPU of the component pipeline with full "
      "640x480 frames on localhost, and the frame hop against ddsperf (same run)."};
  std::vector<double> rates = {10.0, 30.0};
  std::vector<std::uint64_t> frames = {300, 3000};
  int hop_samples = 300;
  bool pong = false, pong_report = false, pong_shm = false, skip_pipeline = false;
  std::vector<std::string> security;
  int domain = -1;
  double warmup_s = 1.0;
  std::string sched = ToString(kRealtimePath);
  app.add_option("--rates", rates, "frame rates to measure, Hz (default 10 30)");
  app.add_option("--frames", frames, "frames per rate (default 300 3000)");
  app.add_option("--warmup", warmup_s,
                 "seconds of frames at the start of each rate left out of p50/p99/max/degraded "
                 "(their max is shown apart; they still count as lost; default 1)");
  app.add_option("--hop-samples", hop_samples,
                 "ping-pong samples for the frame hop, after one warm-up second (default 300)");
  app.add_option("--sched", sched,
                 "scheduling of this process and every process it starts (components, pong, "
                 "ddsperf): none | fifo:PRIO | rr:PRIO | nice:N (default fifo:20, as "
                 "deploy/etde@.service; falls back to none with a warning when not permitted)");
  bool glibc_malloc = false;
  app.add_flag("--glibc-malloc", glibc_malloc,
               "every process keeps glibc's default malloc settings (ETDE_GLIBC_MALLOC=1: no "
               "RetainFreedMemory/PrefaultHeap, no tunables for ddsperf), to measure their effect");
  app.add_flag("--skip-pipeline", skip_pipeline, "only the frame hop against ddsperf");
  std::vector<std::string> transports = {"udp"};
  app.add_option("--transport", transports,
                 "the camera->ETDE transports to measure, each with the pipeline and the frame "
                 "hop against ddsperf, in this order in one run: udp (the loopback profile), "
                 "shm (+ deploy/cyclonedds-shm.xml, Cyclone's iceoryx path, with a RouDi of "
                 "deploy/roudi.toml started and stopped by the bench; frames serialised into "
                 "the chunk: etde-camera --shm-frames serialised) and shm-loan (the same, frames "
                 "in loaned chunks of etde/frame/shm, read in place: --shm-frames loan; the hop "
                 "then ping-pongs PointCloudFrameShm the same way); with udp and another, also "
                 "the comparison table (default udp)")
      ->check(CLI::IsMember({"udp", "shm", "shm-loan"}));
  bool multihost = false;
  app.add_flag("--multihost", multihost,
               "also run the pipeline across deploy/netns-lab's namespaces (root; pig-main: "
               "camera, pose, relay; pig-aux: elbow, tee; surface: monitor) at each rate and "
               "print it against loopback with the tether's bytes per second and the on-board "
               "latency with the tether clean vs impaired (2 Mbit/s, 5 % loss, a 5 s cut); with "
               "--security also the secured pipeline per mode; no frame hop against ddsperf");
  app.add_option("--domain", domain, "DDS domain id (default: random)");
  std::string soak;
  etde::bench::SoakOptions soak_options;
  app.add_option("--soak", soak,
                 "instead of the tables above: the soak, the whole pipeline (camera, pose, elbow, "
                 "tee, monitor) at 30 Hz for DURATION (120, 2m, 1h), sampled every "
                 "--soak-interval: RSS, fds, threads, CPU per process, latency, lost and "
                 "degraded; exit 1 on growth after the first interval, varying fds or threads, "
                 "an exited process or a lost frame (soak.h)");
  app.add_option("--soak-interval", soak_options.interval_s,
                 "seconds per soak sample (default 60)");
  app.add_option("--soak-rss-mb", soak_options.rss_growth_mb,
                 "bound on each process's RSS growth after the first interval, MB (default 1)");
  app.add_flag("--pong", pong, "internal: the echo side of the frame hop");
  app.add_flag("--pong-report", pong_report, "internal: with --pong, echo reports, not frames");
  app.add_flag("--pong-shm", pong_shm,
               "internal: with --pong, echo PointCloudFrameShm samples in loaned chunks");
  app.add_option("--security", security,
                 "also measure what DDS Security costs, for the frame hop and a report hop at "
                 "30 Hz, in each of these modes: none (no DDS Security), open (authenticated, "
                 "access-controlled, not protected), sign (AES-GMAC), encrypt (AES-GCM); e.g. "
                 "--security none open sign encrypt. Makes a PKI per mode with "
                 "deploy/security/make-pki.sh in the logs directory")
      ->check(CLI::IsMember({"none", "open", "sign", "encrypt"}));
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  g_bin_dir = ETDE_BIN_DIR;
  return etde::io::RunReportingErrors("etde-dds-bench", [&]() -> int {
    if (pong) {
      return RunPong(domain, pong_report ? HopPayload::kReport
                             : pong_shm  ? HopPayload::kFrameShm
                                         : HopPayload::kFrame);
    }
    if (rates.size() != frames.size())
      throw etde::io::ConfigError("--rates and --frames differ in length");
    if (warmup_s < 0) throw etde::io::ConfigError("--warmup: must be >= 0 s");
    if ((multihost || !soak.empty()) && transports != std::vector<std::string>{"udp"})
      throw etde::io::ConfigError("--transport: only udp with --multihost or --soak");
    // Before any participant: Cyclone's threads and every child inherit the policy.
    Scheduling scheduling = ParseScheduling(sched);
    std::string sched_note = ToString(scheduling);
    if (const std::string err = ApplyScheduling(scheduling); !err.empty()) {
      std::fprintf(stderr, "warning: --sched %s: %s; measuring with the default scheduling\n",
                   sched.c_str(), err.c_str());
      sched_note = "none (" + sched + " not permitted)";
    }
    if (glibc_malloc) {
      setenv("ETDE_GLIBC_MALLOC", "1", 1);  // before our own participants, inherited by all
      g_ddsperf_env.clear();
    }
    const LoopbackConfig config = ChooseLoopbackConfig(std::string(ETDE_SOURCE_DIR) + "/deploy");
    if (!config.warning.empty()) std::fprintf(stderr, "warning: %s\n", config.warning.c_str());
    setenv("CYCLONEDDS_URI", config.uri.c_str(), 1);
    // Unless given: a domain no other test, benchmark or demo on this machine is using.
    std::optional<DomainClaim> domain_claim;
    if (domain < 0) domain = domain_claim.emplace(1 + static_cast<int>(getpid() % 230)).id();
    const std::string logs = std::string(ETDE_BIN_DIR) + "/../dds_bench_logs";
    std::system(("mkdir -p " + logs).c_str());
    std::fprintf(stderr, "etde-dds-bench: domain %d, %s, scheduling %s, logs in %s\n", domain,
                 config.uri.c_str(), sched_note.c_str(), logs.c_str());
    InstallStopHandlers();
    if (!soak.empty()) {
      soak_options.duration_s = etde::bench::ParseDuration(soak);
      soak_options.domain = domain;
      soak_options.warmup_s = warmup_s;
      soak_options.bin_dir = g_bin_dir;
      soak_options.logs = logs + "/soak-" + std::to_string(getpid());
      std::filesystem::create_directories(soak_options.logs);
      soak_options.scenario = std::string(ETDE_SOURCE_DIR) + "/config/scenarios/prototype.yaml";
      soak_options.sched = sched_note;
      return etde::bench::RunSoak(soak_options);
    }
    // Per --transport: the pipeline at each rate, then (not with --multihost) the frame hop
    // against ddsperf, all with that transport's profile; shm with a RouDi of the bench's own.
    const bool hops = !multihost;
    std::vector<TransportRun> runs;
    bool roudi_started = false;
    for (const std::string& transport : transports) {
      TransportRun run;
      run.transport = transport;
      std::string uri = config.uri;
      const bool shm = transport != "udp";
      if (shm) {
        if (!roudi_started) StartRoudi(logs);
        roudi_started = true;
        uri += ",file://" + std::string(ETDE_SOURCE_DIR) + "/deploy/cyclonedds-shm.xml";
      }
      setenv("CYCLONEDDS_URI", uri.c_str(), 1);  // our participants and every child's
      if (!skip_pipeline) {
        for (std::size_t i = 0; i < rates.size(); ++i) {
          std::fprintf(stderr, "%s: pipeline at %.0f Hz, %llu frames...\n", transport.c_str(),
                       rates[i], static_cast<unsigned long long>(frames[i]));
          run.results.push_back(
              RunPipeline(domain, rates[i], frames[i], warmup_s, logs,
                          std::string(ETDE_SOURCE_DIR) + "/config/scenarios/prototype.yaml",
                          transport == "shm" ? "serialised" : "loan"));
        }
      }
      if (hops) {
        std::fprintf(stderr, "%s: frame hop (etde %s ping-pong, 30 Hz)...\n", transport.c_str(),
                     transport == "shm-loan" ? "PointCloudFrameShm" : "PointCloudFrame");
        run.ours = RunHop(domain, 30.0, hop_samples, "/proc/self/exe", logs,
                          transport == "shm-loan" ? HopPayload::kFrameShm : HopPayload::kFrame);
        std::fprintf(stderr, "%s: ddsperf ping/pong, size 4915200, 30 Hz...\n", transport.c_str());
        run.ref = RunDdsperf(domain, 30.0, std::max(5, hop_samples / 30) + 1, logs, shm);
      }
      runs.push_back(std::move(run));
    }
    setenv("CYCLONEDDS_URI", config.uri.c_str(), 1);
    const std::vector<PipelineResult>& results = runs.front().results;
    // A PKI per security mode whose governance protects every topic with that mode's kind
    // (make-pki.sh --onboard MODE --tether MODE); "" for none.
    const auto make_pki = [&](const std::string& mode) -> std::string {
      if (mode == "none") return "";
      const std::string pki = logs + "/pki-" + mode;
      const std::string cmd = std::string(ETDE_SOURCE_DIR) +
                              "/deploy/security/make-pki.sh --onboard " + mode + " --tether " +
                              mode + " " + pki + " >" + logs + "/make-pki-" + mode + ".log 2>&1";
      if (std::system(cmd.c_str()) != 0)
        throw etde::io::IoError("make-pki.sh failed for --security " + mode + "; see " + logs +
                                "/make-pki-" + mode + ".log");
      return pki;
    };
    const std::string scenario = std::string(ETDE_SOURCE_DIR) + "/config/scenarios/prototype.yaml";
    if (multihost) {
      // Per rate: the namespaces with the tether alternately clean and impaired (no security);
      // then per --security mode the whole pipeline under that mode, on loopback and across the
      // namespaces (tether clean), each measured by etde-monitor alike.
      struct Row {
        std::string path, security;
        MultihostResult r;
      };
      std::vector<std::vector<Row>> rows(rates.size());
      for (std::size_t i = 0; i < rates.size(); ++i) {
        std::fprintf(stderr,
                     "pipeline across namespaces at %.0f Hz, %llu frames, tether clean and "
                     "impaired...\n",
                     rates[i], static_cast<unsigned long long>(frames[i]));
        rows[i].push_back({"across namespaces", "none, tether clean/impaired",
                           RunMultihost(domain, rates[i], frames[i], warmup_s, logs, scenario, true,
                                        "", true, config.uri)});
        for (const std::string& mode : security) {
          const std::string pki = make_pki(mode);
          for (const bool ns : {false, true}) {
            std::fprintf(stderr, "pipeline %s at %.0f Hz, security %s...\n",
                         ns ? "across namespaces" : "on loopback", rates[i], mode.c_str());
            rows[i].push_back({ns ? "across namespaces" : "loopback, monitored", mode,
                               RunMultihost(domain, rates[i], frames[i], warmup_s, logs, scenario,
                                            ns, pki, false, config.uri)});
          }
        }
        for (const Row& row : rows[i]) {
          if (!row.r.error.empty()) throw std::runtime_error(row.r.error);
        }
      }
      std::printf(
          "\n## etde-dds-bench --multihost (640x480 frames, scheduling %s; first %.1f s of "
          "frames left out)\n\n"
          "loopback: every component on `lo`, reports taken by the bench itself; loopback, "
          "monitored: the same, reports recorded by etde-monitor (as across namespaces); across "
          "namespaces: deploy/lab/hosts.yaml, reports recorded by etde-monitor in pig-main "
          "(on-board) and on the surface (through etde-tether and the tether). Security MODE: "
          "every process under its own identity of make-pki.sh --onboard MODE --tether MODE "
          "(every topic open / signed / encrypted).\n\n",
          sched_note.c_str(), warmup_s);
      std::printf(
          "| rate | path | security | frames | reports | degraded | camera->report p50 / p99 / "
          "max ms | tether bytes/s pig-main->surface / back | on-board bytes/s pig-main->pig-aux "
          "| load avg min / mean / max |\n|---|---|---|---|---|---|---|---|---|---|\n");
      const auto latency = [](const Percentiles& p) {
        char b[96];
        std::snprintf(b, sizeof b, "%.2f / %.2f / %.2f", p.p50, p.p99, p.max);
        return std::string(b);
      };
      for (std::size_t i = 0; i < rates.size(); ++i) {
        if (i < results.size()) {
          const auto& r = results[i];
          std::printf("| %.0f Hz | loopback | none | %llu | %llu | %llu | %s | - | - | %s |\n",
                      r.rate, static_cast<unsigned long long>(r.frames),
                      static_cast<unsigned long long>(r.reports),
                      static_cast<unsigned long long>(r.degraded), latency(r.latency_ms).c_str(),
                      r.load.c_str());
        }
        for (const Row& row : rows[i]) {
          const MultihostResult& m = row.r;
          const bool ns = row.path == "across namespaces";
          char bytes[96] = "-", onboard[32] = "-";
          if (ns) {
            std::snprintf(bytes, sizeof bytes, "%.0f / %.0f", m.tether_tx_bytes_s,
                          m.tether_rx_bytes_s);
            std::snprintf(onboard, sizeof onboard, "%.0f", m.onboard_tx_bytes_s);
          }
          std::printf("| %.0f Hz | %s%s | %s | %llu | %llu | %llu | %s | %s | %s | %s |\n", m.rate,
                      row.path.c_str(), ns ? ", on-board" : "", row.security.c_str(),
                      static_cast<unsigned long long>(m.frames),
                      static_cast<unsigned long long>(m.onboard_reports),
                      static_cast<unsigned long long>(m.degraded), latency(m.onboard_ms).c_str(),
                      bytes, onboard, m.load.c_str());
          if (m.clean_ms.n > 0) {
            std::printf(
                "| %.0f Hz | ... on-board, tether clean windows | | | %zu | | %s | | | |\n"
                "| %.0f Hz | ... on-board, tether impaired or cut windows | | | %zu | | %s "
                "(p99 %.2fx clean) | | | |\n",
                m.rate, m.clean_ms.n, latency(m.clean_ms).c_str(), m.rate, m.impaired_ms.n,
                latency(m.impaired_ms).c_str(),
                m.clean_ms.p99 > 0 ? m.impaired_ms.p99 / m.clean_ms.p99 : 0.0);
          }
          if (ns) {
            std::printf("| %.0f Hz | ... surface | %s | | %llu | - | %s | | | |\n", m.rate,
                        row.security.c_str(), static_cast<unsigned long long>(m.surface_reports),
                        latency(m.surface_ms).c_str());
          }
        }
      }
    }
    const double hop_rate = 30.0;
    // DDS Security's cost: the same hops with the bench identity of a PKI per mode.
    struct SecurityRow {
      std::string mode;
      HopStats frame, report;
    };
    std::vector<SecurityRow> security_rows;
    for (const std::string& mode : security) {
      std::string uri = config.uri;
      if (const std::string pki = make_pki(mode); !pki.empty()) {
        uri += ",file://" + pki + "/bench/cyclonedds-security.xml";
      }
      setenv("CYCLONEDDS_URI", uri.c_str(), 1);  // this process's participants and the pong's
      std::fprintf(stderr, "security %s: frame hop, then report hop, 30 Hz...\n", mode.c_str());
      SecurityRow row{
          mode, RunHop(domain, hop_rate, hop_samples, "/proc/self/exe", logs),
          RunHop(domain, hop_rate, hop_samples, "/proc/self/exe", logs, HopPayload::kReport)};
      security_rows.push_back(row);
    }
    const auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
    const auto print_security = [&] {
      if (security_rows.empty()) return;
      std::printf(
          "\nDDS Security (Cyclone's plugins; make-pki.sh --onboard MODE --tether MODE), 30 Hz "
          "ping-pong, one hop = round trip / 2, first second dropped; p50 / p99 over samples, "
          "and the ratio of the mean to the first row's:\n\n");
      std::printf(
          "| security | frame hop (4,915,200 B) p50 / p99 / max ms | frame hop mean ms (x) | "
          "report hop p50 / p99 / max ms | report hop mean ms (x) | samples frame / report |\n");
      std::printf("|---|---|---|---|---|---|\n");
      const SecurityRow& base = security_rows.front();
      for (const SecurityRow& r : security_rows) {
        std::printf(
            "| %s | %.2f / %.2f / %.2f | %.2f (%.2f) | %.3f / %.3f / %.3f | %.3f (%.2f) | "
            "%zu / %zu |\n",
            r.mode.c_str(), r.frame.pooled.p50, r.frame.pooled.p99, r.frame.max, r.frame.mean,
            ratio(r.frame.mean, base.frame.mean), r.report.pooled.p50, r.report.pooled.p99,
            r.report.max, r.report.mean, ratio(r.report.mean, base.report.mean), r.frame.n,
            r.report.n);
      }
    };
    if (multihost) {  // no frame hop against ddsperf
      print_security();
      return 0;
    }
    for (const TransportRun& run : runs) {
      const std::vector<PipelineResult>& results = run.results;
      const HopStats& ours = run.ours;
      const HopStats& ref = run.ref;

      std::printf(
          "\n## etde-dds-bench, transport %s (640x480 frames, 4,915,200 B of points, %s%s, "
          "scheduling %s, malloc %s)\n\n",
          run.transport.c_str(),
          config.full ? "cyclonedds-loopback.xml" : "cyclonedds-loopback-nomin.xml",
          run.transport == "udp" ? "" : " + cyclonedds-shm.xml, RouDi deploy/roudi.toml",
          sched_note.c_str(), glibc_malloc ? "glibc defaults" : "RetainFreedMemory");
      if (!results.empty()) {
        std::printf(
            "Latency statistics leave out the first %.1f s of frames (warm-up: first-touch page "
            "faults, discovery); their max is in its own column, and they count as lost if "
            "lost.\n\n",
            warmup_s);
        std::printf(
            "| rate | frames | reports | lost | degraded | camera->report p50 / p99 / max ms | "
            "warm-up max ms | camera->ETDE publish p50 / p99 ms | CPU %% camera / pose / elbow / "
            "tee | load avg (1 min) min / mean / max |\n");
        std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
        for (const auto& r : results) {
          std::printf(
              "| %.0f Hz | %llu | %llu | %llu | %llu | %.2f / %.2f / %.2f | %.1f | %.2f / %.2f | "
              "%.0f / %.0f / %.0f / %.0f | %s |\n",
              r.rate, static_cast<unsigned long long>(r.frames),
              static_cast<unsigned long long>(r.reports),
              static_cast<unsigned long long>(r.frames - std::min(r.frames, r.reports)),
              static_cast<unsigned long long>(r.degraded), r.latency_ms.p50, r.latency_ms.p99,
              r.latency_ms.max, r.warmup_max_ms, r.etde_ms.p50, r.etde_ms.p99,
              r.cpu_percent.at("etde-camera"), r.cpu_percent.at("etde-pose"),
              r.cpu_percent.at("etde-elbow"), r.cpu_percent.at("etde-tee"), r.load.c_str());
        }
        std::printf(
            "\n| rate | camera->pose received p50 / p99 ms | camera->later estimate received p50 / "
            "p99 ms | tail frames (>= p99) | ... mostly before the pose / in EDE-TDE work / after "
            "the estimates | page faults per frame camera / pose / elbow / tee |\n");
        std::printf("|---|---|---|---|---|---|\n");
        for (const auto& r : results) {
          std::printf(
              "| %.0f Hz | %.2f / %.2f | %.2f / %.2f | %zu | %zu / %zu / %zu | %.0f / %.0f / %.0f "
              "/ "
              "%.0f |\n",
              r.rate, r.pose_ms.p50, r.pose_ms.p99, r.estimates_ms.p50, r.estimates_ms.p99, r.tail,
              r.tail_in_frame_hop, r.tail_in_work, r.tail_in_report,
              r.faults_per_frame.at("etde-camera"), r.faults_per_frame.at("etde-pose"),
              r.faults_per_frame.at("etde-elbow"), r.faults_per_frame.at("etde-tee"));
        }
        std::printf(
            "\n| rate | camera frame writer (Cyclone statistics) | camera dds_write ms |\n");
        std::printf("|---|---|---|\n");
        for (const auto& r : results) {
          std::printf("| %.0f Hz | %s | %s |\n", r.rate, r.camera_writer.c_str(),
                      r.camera_write_ms.c_str());
        }
      }
      std::printf(
          "\nFrame hop, 30 Hz, one hop = round trip / 2. Both rows use ddsperf's own statistic: "
          "per 1 s window p50 and p99 (at 30 samples a window's p99 is its max), median over the "
          "windows; the first second dropped. Mean and max are over all samples; ddsperf gives no "
          "raw samples, so the p99 over samples exists for ours only. ddsperf runs with the same "
          "profile, scheduling and malloc settings (GLIBC_TUNABLES) as the components.\n\n");
      std::printf(
          "| frame hop | samples | windows | mean ms | median window p50 ms | median window p99 "
          "ms | max ms | p50 / p99 over samples ms | load avg min / mean / max |\n");
      std::printf("|---|---|---|---|---|---|---|---|---|\n");
      std::printf(
          "| etde %s ping-pong | %zu | %zu | %.2f | %.2f | %.2f | %.2f | %.2f / %.2f | %s |\n",
          run.transport == "shm-loan" ? "PointCloudFrameShm (loaned)" : "PointCloudFrame", ours.n,
          ours.windows, ours.mean, ours.median_window_p50, ours.median_window_p99, ours.max,
          ours.pooled.p50, ours.pooled.p99, ours.load.c_str());
      std::printf(
          "| ddsperf%s ping/pong KS 4915200 B | %zu | %zu | %.2f | %.2f | %.2f | %.2f | - | %s |\n",
          run.transport == "udp" ? "" : " -L", ref.n, ref.windows, ref.mean, ref.median_window_p50,
          ref.median_window_p99, ref.max, ref.load.c_str());
      std::printf(
          "\nframe hop ratio etde/ddsperf (%s): median window p50 %.2f, mean %.2f, median window "
          "p99 %.2f (target <= 1.5)\n",
          run.transport.c_str(), ratio(ours.median_window_p50, ref.median_window_p50),
          ratio(ours.mean, ref.mean), ratio(ours.median_window_p99, ref.median_window_p99));
    }
    PrintTransportComparison(runs);
    print_security();
    return 0;
  });
}
