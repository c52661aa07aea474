// etde-camera: frame ingest. Publishes ToF frames on etde/frame from the live simulator (a
// scenario rendered at the camera rate) or from a recording (replayed at its recorded rate or a
// fixed rate), optionally looping. On the PIG this is where the Helios2 driver plugs in.
#include <dds/ddsc/dds_loan_api.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/health.h"
#include "etde/dds/options.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/roudi_pools.h"
#include "etde/dds/scheduling.h"
#include "etde/dds/signals.h"
#include "etde/dds/writer_stats.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde/io/recording.h"
#include "etde/sim/ground_truth_json.h"
#include "etde/sim/scenario.h"
#include "etde/sim/simulator.h"

namespace {

namespace fs = std::filesystem;
using namespace etde::dds;
using etde::io::ConfigError;

// How frames go over shared memory (--shm-frames): loaned chunks of etde/frame/shm's fixed-size
// PointCloudFrameShm, or PointCloudFrame serialised into the chunk by Cyclone (etde/frame).
enum class ShmFrames { kLoan, kSerialised };

struct CameraOptions {
  fs::path scenario;
  std::vector<std::string> scenario_sets;
  fs::path recording;
  std::string point_frame = "camera";
  std::uint64_t seed = 1;
  std::optional<double> rate;
  std::optional<double> from, to;
  bool loop = false;
  std::uint64_t count = 0;
  std::uint64_t preload = 0;
  fs::path truth;
  std::string sensor_id;
  int wait_readers = 1;
  double wait_timeout_s = 30.0;
  fs::path stats;  // --stats: the exit statistics as JSON
  ShmFrames shm_frames = ShmFrames::kLoan;
};

// Where frames come from: frame i of a finite sequence (a simulated run or a recording).
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual std::uint64_t size() const = 0;
  virtual double natural_rate_hz() const = 0;
  // Fills frame i of the sequence as stream frame `index`; `truth_line` gets its ground truth
  // JSON (empty when the source has none).
  virtual void Get(std::uint64_t i, std::uint64_t index, etde::Frame& frame,
                   std::string& truth_line) = 0;
};

class SimulatorSource : public FrameSource {
 public:
  SimulatorSource(const CameraOptions& o)
      : scenario_(etde::sim::LoadScenario(o.scenario, o.scenario_sets)),
        sim_(MakeSimulator(scenario_, o.seed)),
        rate_(o.rate.value_or(scenario_.camera.rate_hz)),
        from_(o.from.value_or(0.0)) {
    const double to = o.to.value_or(sim_.run_length_m());
    if (from_ < 0.0 || to > sim_.run_length_m() + 1e-9 || to < from_) {
      throw ConfigError("--from/--to: need 0 <= from <= to <= " +
                        std::to_string(sim_.run_length_m()) + " m (the run's length)");
    }
    count_ = sim_.FrameCount(rate_, from_, to);
  }
  std::uint64_t size() const override { return count_; }
  double natural_rate_hz() const override { return scenario_.camera.rate_hz; }
  void Get(std::uint64_t i, std::uint64_t index, etde::Frame& frame,
           std::string& truth_line) override {
    // The noise depends on (seed, index): a second loop renders fresh noise, and the ground
    // truth carries the stream's frame index.
    sim_.Render(sim_.StationOfFrame(i, rate_, from_), index, frame, truth_);
    // A live camera stamps frames at capture.
    frame.meta.stamp_ns = RealtimeNs();
    frame.meta.has_stamp = true;
    truth_line = etde::sim::GroundTruthJson(truth_);
  }

 private:
  static etde::sim::Simulator MakeSimulator(const etde::sim::Scenario& s, std::uint64_t seed) {
    try {
      return etde::sim::Simulator(s, s.camera, seed);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("--scenario: ") + e.what());
    }
  }
  etde::sim::Scenario scenario_;
  etde::sim::Simulator sim_;
  etde::sim::FrameTruth truth_;
  double rate_;
  double from_;
  std::uint64_t count_ = 0;
};

class RecordingSource : public FrameSource {
 public:
  RecordingSource(const CameraOptions& o, double config_rate_hz)
      : reader_(o.recording, etde::io::ParsePointFrame(o.point_frame)), rate_(config_rate_hz) {
    if (reader_.size() == 0) throw etde::io::IoError(o.recording.string() + ": no frames");
    // The recorded rate: median stamp difference, when every frame has a stamp.
    std::vector<double> dt;
    for (std::size_t i = 1; i < reader_.size(); ++i) {
      if (!reader_.meta(i).has_stamp || !reader_.meta(i - 1).has_stamp) {
        dt.clear();
        break;
      }
      dt.push_back(static_cast<double>(reader_.meta(i).stamp_ns - reader_.meta(i - 1).stamp_ns));
    }
    if (!dt.empty()) {
      std::nth_element(dt.begin(), dt.begin() + dt.size() / 2, dt.end());
      if (dt[dt.size() / 2] > 0) rate_ = 1e9 / dt[dt.size() / 2];
    }
  }
  std::uint64_t size() const override { return reader_.size(); }
  double natural_rate_hz() const override { return rate_; }
  void Get(std::uint64_t i, std::uint64_t /*index*/, etde::Frame& frame,
           std::string& truth_line) override {
    reader_.Read(i, frame);
    truth_line.clear();
  }

 private:
  etde::io::RecordingReader reader_;
  double rate_;
};

// One dds_write of a frame: wall time, and of it on a CPU, waiting for a CPU, blocked.
struct WriteProbe {
  std::uint64_t n = 0;
  double wall_ms = 0, cpu_ms = -1, wait_ms = -1;
  long voluntary = 0, involuntary = 0, faults = 0;
  static WriteProbe Between(std::uint64_t n, std::int64_t w0, std::int64_t w1, const ThreadTimes& a,
                            const ThreadTimes& b) {
    WriteProbe p;
    p.n = n;
    p.wall_ms = static_cast<double>(w1 - w0) * 1e-6;
    if (a.on_cpu_ns >= 0 && b.on_cpu_ns >= 0) {
      p.cpu_ms = static_cast<double>(b.on_cpu_ns - a.on_cpu_ns) * 1e-6;
      p.wait_ms = static_cast<double>(b.run_queue_ns - a.run_queue_ns) * 1e-6;
    }
    p.voluntary = b.voluntary_switches - a.voluntary_switches;
    p.involuntary = b.involuntary_switches - a.involuntary_switches;
    p.faults = (b.minor_faults - a.minor_faults) + (b.major_faults - a.major_faults);
    return p;
  }
};

// The frames to publish: frame n of the stream is frame n mod size of the source, or of its
// first --preload frames, rendered or read once and then published from memory.
class FrameFeed {
 public:
  FrameFeed(FrameSource& source, const CameraOptions& o)
      : source_(source),
        preloaded_(o.preload > 0),
        renumber_(!o.scenario.empty() || o.preload > 0) {
    if (preloaded_) {
      const std::uint64_t n = std::min<std::uint64_t>(o.preload, source.size());
      cache_.resize(n);
      cache_truth_.resize(n);
      for (std::uint64_t i = 0; i < n && !StopRequested(); ++i) {
        source.Get(i, i, cache_[i], cache_truth_[i]);
        std::fprintf(stderr, "\retde-camera: preloading %llu/%llu",
                     static_cast<unsigned long long>(i + 1), static_cast<unsigned long long>(n));
      }
      std::fprintf(stderr, "\n");
    }
    const std::uint64_t run_frames = preloaded_ ? cache_.size() : source.size();
    size_ = run_frames;
    total_ = o.count > 0 ? o.count : ((o.loop || preloaded_) ? UINT64_MAX : run_frames);
  }

  std::uint64_t total() const { return total_; }

  // Stream frame n, stamped now when preloaded (a source stamps its own); `truth_line` gets its
  // ground truth, empty when there is none or it was written on an earlier pass.
  etde::Frame& At(std::uint64_t n, std::string& truth_line) {
    const std::uint64_t i = n % size_;
    etde::Frame* frame = &live_;
    if (preloaded_) {
      frame = &cache_[i];
      truth_line = n < cache_.size() ? cache_truth_[i] : std::string();
      frame->meta.stamp_ns = RealtimeNs();
      frame->meta.has_stamp = true;
    } else {
      source_.Get(i, n, live_, truth_line);
    }
    // Frame indices keep increasing across loops of the simulator; a recording's own indices
    // restart on a loop (ETDE resets its warm start on a backward jump).
    if (renumber_) frame->meta.index = n;
    return *frame;
  }

 private:
  FrameSource& source_;
  bool preloaded_;
  bool renumber_;
  std::vector<etde::Frame> cache_;
  std::vector<std::string> cache_truth_;
  etde::Frame live_;
  std::uint64_t size_ = 0;
  std::uint64_t total_ = 0;
};

// The frame writer. With shared memory, the frame is first checked against the largest chunk
// RouDi has (read once, roudi_pools.h): iceoryx aborts a process that asks for a larger one.
// A frame that fits goes over shared memory, with a network writer beside it for when the pool
// has run out (Cyclone gives up on a chunk after ~10 ms of retries: dds_loan_sample fails, or
// dds_write with OUT_OF_RESOURCES, and delivers nothing; that frame and the next 10 s of frames
// go over the network, with a warning in health, before shared memory is tried again). A frame
// that never fits makes the network writer the only one, from the start, with a standing
// warning in health. With loans (the default) the frame goes on etde/frame/shm while a reader
// of it (a local ETDE) is matched, else on etde/frame over the network (an ETDE on another
// machine reads only etde/frame).
class FrameWriter {
 public:
  // `first`: the stream's first frame (every frame has its size).
  FrameWriter(Participant& participant, HealthReporter& health, const etde::Frame& first,
              ShmFrames shm_frames)
      : health_(health) {
    if (!participant.transport().shared_memory) {
      primary_ = participant.CreateWriter(Topic::kFrame);
      return;
    }
    const std::uint32_t largest = LargestChunkPayload(ReadRoudiPools(3.0));
    const std::uint64_t frame_bytes = first.points.size() * sizeof(etde::PointXYZI);
    // A loan is the whole fixed-size sample; a serialised frame the points plus < 1 kB of header
    // fields and iceoryx's headers.
    const bool loan = shm_frames == ShmFrames::kLoan && FitsShmFrame(first) &&
                      sizeof(etde_msg_PointCloudFrameShm) + 1024 <= largest;
    fits_ = loan || frame_bytes + 1024 <= largest;
    std::fprintf(stderr,
                 "etde-camera: shared memory: RouDi's largest chunk %u B, a frame %llu B%s\n",
                 largest, static_cast<unsigned long long>(frame_bytes),
                 loan    ? ": loaned etde/frame/shm samples"
                 : fits_ ? ": serialised into the chunk"
                         : ": frames over the network");
    if (loan) {
      loan_ = participant.CreateWriter(Topic::kFrameShm);
      if (!dds_is_loan_available(loan_)) {
        throw DdsError("etde/frame/shm: Cyclone offers no loan on its writer (not on iceoryx)");
      }
      primary_ = network_ = participant.CreateNetworkWriter(Topic::kFrame);
    } else if (fits_) {
      primary_ = participant.CreateWriter(Topic::kFrame);
      network_ = participant.CreateNetworkWriter(Topic::kFrame);
    } else {
      primary_ = participant.CreateNetworkWriter(Topic::kFrame);
      health_.SetTransportNote(kNote);
    }
  }
  // The etde/frame writer (the network one with loans) and etde/frame/shm's (0 without loans).
  dds_entity_t primary() const { return primary_; }
  dds_entity_t loan() const { return loan_; }
  // Both writers matched `count` readers (a fallback frame must not be lost to discovery). With
  // loans, a local ETDE's etde/frame/shm reader follows its etde/frame one within moments (one
  // participant makes both): it gets up to kLoanMatchS more, after which an ETDE on another
  // machine (which has none) reads etde/frame.
  bool WaitForReaders(int count, double timeout_s) const {
    const bool matched = etde::dds::WaitForReaders(primary_, count, timeout_s) &&
                         (network_ == 0 || network_ == primary_ ||
                          etde::dds::WaitForReaders(network_, count, timeout_s));
    if (matched && loan_ != 0) etde::dds::WaitForReaders(loan_, count, kLoanMatchS);
    return matched;
  }
  void Write(const etde::Frame& frame, const std::string& sensor_id) {
    const std::int64_t now = MonotonicNs();
    if (network_ == 0 || now >= network_until_ns_) {
      const dds_return_t rc =
          loan_ != 0 ? WriteLoaned(frame, sensor_id) : WriteSerialised(frame, sensor_id, primary_);
      if (rc == DDS_RETCODE_OK) {
        if (network_until_ns_ != 0) health_.SetTransportNote("");
        network_until_ns_ = 0;
        return;
      }
      if (network_ == 0 || rc != DDS_RETCODE_OUT_OF_RESOURCES) Check(rc, "publishing a frame");
      network_until_ns_ = now + kNetworkHoldNs;
      health_.SetTransportNote(kNote);
      health_.ReportProblem("frame " + std::to_string(frame.meta.index) +
                            ": RouDi's frame pool ran out of chunks (deploy/roudi.toml)");
    }
    Check(WriteSerialised(frame, sensor_id, network_), "publishing a frame over the network");
  }

 private:
  // publish_ns is taken right before the frame is copied out: camera->X latencies include the
  // copy or serialisation, any WHC throttling and the hand-over, not the render before.
  dds_return_t WriteSerialised(const etde::Frame& frame, const std::string& sensor_id,
                               dds_entity_t writer) {
    FrameToWire(frame, sensor_id, RealtimeNs(), msg_);
    return dds_write(writer, &msg_);
  }
  // The frame goes straight into a loaned chunk (its only copy); while no reader of
  // etde/frame/shm is matched, over etde/frame instead.
  dds_return_t WriteLoaned(const etde::Frame& frame, const std::string& sensor_id) {
    dds_publication_matched_status_t st{};
    Check(dds_get_publication_matched_status(loan_, &st), "reading publication-matched status");
    if (st.current_count == 0) return WriteSerialised(frame, sensor_id, network_);
    const std::int64_t publish_ns = RealtimeNs();
    void* chunk = nullptr;
    // NULL after ~10 ms when the pool has no chunk left (Cyclone's shm_create_chunk).
    if (dds_loan_sample(loan_, &chunk) != DDS_RETCODE_OK) return DDS_RETCODE_OUT_OF_RESOURCES;
    FrameToShmWire(frame, sensor_id, publish_ns, *static_cast<etde_msg_PointCloudFrameShm*>(chunk));
    return dds_write(loan_, chunk);  // hands the chunk over, also on failure
  }

  static constexpr const char* kNote = "shared memory pool cannot hold a frame: network path";
  static constexpr std::int64_t kNetworkHoldNs = 10'000'000'000;
  static constexpr double kLoanMatchS = 2.0;
  HealthReporter& health_;
  dds_entity_t primary_ = 0;
  dds_entity_t network_ = 0;
  dds_entity_t loan_ = 0;
  bool fits_ = false;
  std::int64_t network_until_ns_ = 0;
  etde_msg_PointCloudFrame msg_{};  // borrows the frame's points (convert.h)
};

// What the publish loop did: the frames published, and how long each dds_write took.
struct PublishStats {
  std::uint64_t published = 0;
  std::vector<WriteProbe> writes;  // the last kWriteProbes writes (a ring while publishing)
};

// Publishes the feed's frames on `writer` at `rate` until it ends or a stop is requested;
// writes each published frame's ground truth to `truth_file` when open.
PublishStats PublishLoop(FrameFeed& feed, FrameWriter& writer, HealthReporter& health, double rate,
                         const std::string& sensor_id, std::ofstream& truth_file) {
  PublishStats stats;
  // How long each dds_write took: the last kWriteProbes writes, in a ring allocated and touched
  // here, so that memory stays flat however long the camera runs (etde-dds-bench --soak).
  constexpr std::uint64_t kWriteProbes = 8192;
  stats.writes.resize(static_cast<std::size_t>(
      std::max<std::uint64_t>(1, std::min<std::uint64_t>(feed.total(), kWriteProbes))));
  std::string truth_line;
  const auto period_ns = static_cast<std::int64_t>(1e9 / rate);
  const std::int64_t start_ns = MonotonicNs();
  for (std::uint64_t n = 0; n < feed.total() && !StopRequested(); ++n) {
    const std::int64_t due = start_ns + static_cast<std::int64_t>(n) * period_ns;
    const std::int64_t t0 = MonotonicNs();
    if (t0 < due) SleepUntilMonotonicNs(due);
    if (StopRequested()) break;
    const std::int64_t t1 = MonotonicNs();
    if (t1 - due > period_ns)
      health.ReportProblem("source slower than " + std::to_string(rate) + " Hz");
    const etde::Frame& frame = feed.At(n, truth_line);
    const ThreadTimes before = ReadThreadTimes();
    const std::int64_t w0 = MonotonicNs();
    writer.Write(frame, sensor_id);
    const std::int64_t w1 = MonotonicNs();
    stats.writes[n % stats.writes.size()] =
        WriteProbe::Between(n, w0, w1, before, ReadThreadTimes());
    ++stats.published;
    if (truth_file.is_open() && !truth_line.empty()) {
      // The ground truth of the frame as published (its index may differ after a loop).
      truth_file << truth_line << '\n';
      truth_file.flush();
    }
    health.RecordProcessing(static_cast<double>(MonotonicNs() - t1) * 1e-9);
    health.Poll();
  }
  stats.writes.resize(
      static_cast<std::size_t>(std::min<std::uint64_t>(stats.published, stats.writes.size())));
  return stats;
}

struct Spread {
  double p50 = 0, p99 = 0, max = 0;
};
Spread SpreadOf(const std::vector<WriteProbe>& writes, double WriteProbe::*field) {
  std::vector<double> v;
  v.reserve(writes.size());
  for (const WriteProbe& w : writes) v.push_back(w.*field);
  std::sort(v.begin(), v.end());
  if (v.empty()) return {};
  return {v[v.size() / 2], v[(v.size() * 99) / 100], v.back()};
}

// Why a frame was late, if it was: Cyclone's retransmit and throttle counters for the frame
// writer, p50/p99/max of the dds_write wall time and of its parts, and the five slowest writes.
// On stderr as text; with --stats also as one JSON object in that file (what etde-dds-bench
// reads).
void ReportStats(PublishStats& stats, const WriterStats& writer, const fs::path& stats_file) {
  std::fprintf(stderr, "etde-camera: published %llu frames\n",
               static_cast<unsigned long long>(stats.published));
  std::fprintf(stderr, "etde-camera: frame writer: %s\n", FormatWriterStats(writer).c_str());
  nlohmann::ordered_json j;
  j["published"] = stats.published;
  j["frame_writer"] = {{"available", writer.available},
                       {"rexmit_bytes", writer.rexmit_bytes},
                       {"throttle_count", writer.throttle_count},
                       {"time_throttle_ms", static_cast<double>(writer.time_throttle_ns) * 1e-6}};
  j["dds_write_n"] = stats.writes.size();
  struct Part {
    const char* key;   // in the JSON
    const char* text;  // on stderr
    double WriteProbe::*field;
  };
  constexpr Part kParts[] = {
      {"dds_write_ms", "dds_write ms", &WriteProbe::wall_ms},
      {"dds_write_on_cpu_ms", "dds_write on-CPU ms", &WriteProbe::cpu_ms},
      {"dds_write_waiting_ms", "dds_write waiting-for-CPU ms", &WriteProbe::wait_ms}};
  for (const Part& part : kParts) {
    const Spread s = SpreadOf(stats.writes, part.field);
    j[part.key] = {{"p50", s.p50}, {"p99", s.p99}, {"max", s.max}};
    if (!stats.writes.empty()) {
      std::fprintf(stderr, "etde-camera: %s: p50=%.3f p99=%.3f max=%.3f n=%zu\n", part.text, s.p50,
                   s.p99, s.max, stats.writes.size());
    }
  }
  std::vector<WriteProbe>& writes = stats.writes;
  std::sort(writes.begin(), writes.end(),
            [](const WriteProbe& a, const WriteProbe& b) { return a.wall_ms > b.wall_ms; });
  j["slowest_writes"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < std::min<std::size_t>(5, writes.size()); ++i) {
    const WriteProbe& w = writes[i];
    const double blocked = w.wall_ms - w.cpu_ms - w.wait_ms;
    std::fprintf(stderr,
                 "etde-camera: slow dds_write #%llu: %.2f ms = on-CPU %.2f + waiting %.2f + "
                 "blocked %.2f (switches voluntary %ld involuntary %ld, page faults %ld)\n",
                 static_cast<unsigned long long>(w.n), w.wall_ms, w.cpu_ms, w.wait_ms, blocked,
                 w.voluntary, w.involuntary, w.faults);
    j["slowest_writes"].push_back({{"frame", w.n},
                                   {"wall_ms", w.wall_ms},
                                   {"on_cpu_ms", w.cpu_ms},
                                   {"waiting_ms", w.wait_ms},
                                   {"blocked_ms", blocked},
                                   {"voluntary_switches", w.voluntary},
                                   {"involuntary_switches", w.involuntary},
                                   {"page_faults", w.faults}});
  }
  if (stats_file.empty()) return;
  std::ofstream out(stats_file);
  out << j.dump() << '\n';
  if (!out) throw etde::io::IoError(stats_file.string() + ": cannot write the statistics");
}

int RunCamera(const CommonOptions& common, const CameraOptions& o) {
  const etde::Params params = common.LoadParams();
  if (common.print_qos) {
    PrintQosTable(FramePeriod(params));
    return 0;
  }
  std::unique_ptr<FrameSource> source;
  if (!o.scenario.empty()) {
    source = std::make_unique<SimulatorSource>(o);
  } else {
    source = std::make_unique<RecordingSource>(o, params.camera.rate_hz);
  }
  const double rate = o.rate.value_or(source->natural_rate_hz());
  if (!(rate > 0.0 && rate <= 1000.0)) throw ConfigError("--rate: must be in (0, 1000] Hz");
  if (rate < params.camera.rate_hz * 0.999) {
    std::fprintf(stderr,
                 "etde-camera: warning: publishing at %.2f Hz, slower than camera.rate_hz = %.2f "
                 "Hz: readers will count deadline misses (set camera.rate_hz with --set)\n",
                 rate, params.camera.rate_hz);
  }
  std::ofstream truth_file;
  if (!o.truth.empty()) {
    truth_file.open(o.truth);
    if (!truth_file) throw etde::io::IoError(o.truth.string() + ": cannot write the ground truth");
  }
  const std::string sensor_id =
      o.sensor_id.empty() ? (o.scenario.empty() ? "recording" : "sim") : o.sensor_id;
  FrameFeed feed(*source, o);
  InstallStopHandlers();

  // The frame path's buffers (serialised samples kept until acknowledged, keep-last 2) come
  // from this thread's heap: have it at working size before the first frame, and before
  // discovery starts (the ~0.3 s it takes then delays nothing) (scheduling.h).
  RetainFreedMemory();
  PrefaultHeap(48u * 1024 * 1024);
  Participant participant(common.Domain(), FramePeriod(params));
  HealthReporter health(participant, "camera");
  std::string first_truth;
  const etde::Frame no_frame;
  FrameWriter writer(participant, health, feed.total() > 0 ? feed.At(0, first_truth) : no_frame,
                     o.shm_frames);
  health.Watch(writer.primary(), false, "frames");
  if (writer.loan() != 0) health.Watch(writer.loan(), false, "shared-memory frames");
  if (o.wait_readers > 0 && !writer.WaitForReaders(o.wait_readers, o.wait_timeout_s)) {
    if (StopRequested()) return 0;
    std::fprintf(stderr,
                 "etde-camera: warning: %d reader(s) did not match within %.0f s; "
                 "publishing anyway\n",
                 o.wait_readers, o.wait_timeout_s);
  }
  std::fprintf(stderr, "etde-camera: publishing %s frames at %.2f Hz (domain %d)\n",
               o.scenario.empty() ? o.recording.c_str() : o.scenario.c_str(), rate,
               common.Domain());
  PublishStats stats = PublishLoop(feed, writer, health, rate, sensor_id, truth_file);
  // Let reliable readers take the last frames before the writer goes away.
  dds_sleepfor(DDS_MSECS(200));
  health.PublishStopping();
  ReportStats(stats, ReadWriterStats(writer.loan() != 0 ? writer.loan() : writer.primary()),
              o.stats);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-camera: ToF frame ingest over DDS (etde/frame). Live simulator (--scenario) at the\n"
      "camera rate, or a recording (--recording) at its recorded rate or --rate."};
  CommonOptions common;
  AddCommonOptions(app, common);
  CameraOptions o;
  auto* scenario = app.add_option("--scenario", o.scenario, "scenario YAML: live simulator")
                       ->check(CLI::ExistingFile);
  auto* recording = app.add_option("--recording", o.recording, "recording directory to replay")
                        ->check(CLI::ExistingDirectory);
  scenario->excludes(recording);
  app.add_option("--scenario-set", o.scenario_sets,
                 "scenario override KEY=VALUE, repeatable (e.g. trajectory.speed_m_s=2)");
  app.add_option("--frame", o.point_frame, "recording's point frame: camera | optical");
  app.add_option("--seed", o.seed, "simulator noise seed (same seed, same frames)");
  app.add_option("--rate", o.rate, "publish rate, Hz (default: camera / recorded rate)");
  app.add_option("--from", o.from, "simulator: first station, metres");
  app.add_option("--to", o.to, "simulator: last station, metres");
  app.add_flag("--loop", o.loop, "start over at the end");
  app.add_option("--count", o.count, "stop after N frames (default: one pass)");
  app.add_option("--preload", o.preload,
                 "render/read the first N frames once, then publish them cyclically (benchmarks)");
  app.add_option("--truth", o.truth,
                 "simulator: write each published frame's ground truth "
                 "(JSON Lines) to FILE");
  app.add_option("--sensor-id", o.sensor_id, "sensor id on the wire");
  app.add_option("--wait-readers", o.wait_readers,
                 "wait for N frame readers before publishing (default 1; 0: do not wait)");
  app.add_option("--wait-timeout", o.wait_timeout_s, "seconds to wait for them (default 30)");
  app.add_option("--stats", o.stats,
                 "at exit, write the frame writer's statistics and the dds_write times as one "
                 "JSON object to FILE (etde-dds-bench reads it)");
  const std::map<std::string, ShmFrames> shm_frames = {{"loan", ShmFrames::kLoan},
                                                       {"serialised", ShmFrames::kSerialised}};
  app.add_option("--shm-frames", o.shm_frames,
                 "with shared memory: loan (frames written into loaned chunks of etde/frame/shm, "
                 "the default) | serialised (etde/frame, Cyclone serialises into the chunk)")
      ->transform(CLI::CheckedTransformer(shm_frames, CLI::ignore_case));
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  if (o.scenario.empty() && o.recording.empty() && !common.print_qos) {
    std::fprintf(stderr, "etde-camera: error: give --scenario FILE or --recording DIR (--help)\n");
    return etde::io::kExitUsageError;
  }
  return etde::io::RunReportingErrors("etde-camera", [&] { return RunCamera(common, o); });
}
