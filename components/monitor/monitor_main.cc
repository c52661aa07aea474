// etde-monitor: the surface station. Subscribes to the fused reports, the tracked features and
// every component's health; shows a live terminal view (pipe type, features and their
// parameters, each tracked feature's distance to go and parameters ± σ, health of each
// component), writes detections and state changes as JSON Lines (--events) and every report in
// the offline-results format (--reports), and the decimated preview cloud of etde/preview
// (--preview), and all of it as an MCAP recording of the Foxglove channels (--record). A gap in the
// reports' frame indices is never silent: it becomes a "missed_reports" event ("missed N reports
// (frames a..b)"). With --truth (the camera's ground truth) it ends with a summary: each feature,
// the distance before its start at which it was first detected, and the estimated against the true
// parameters. With --foxglove PORT it serves Foxglove / Lichtblick (foxglove.websocket.v1) and the
// browser status page on that port.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/health.h"
#include "etde/dds/health_json.h"
#include "etde/dds/options.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/scheduling.h"
#include "etde/dds/signals.h"
#include "etde/foxglove/channels.h"
#include "etde/foxglove/recording.h"
#include "etde/foxglove/status_page.h"
#include "etde/foxglove/ws_server.h"
#include "etde/io/cli.h"
#include "etde/io/crash_safe_output.h"
#include "etde/io/errors.h"
#include "etde/offline/report_json.h"
#include "etde/params.h"

namespace {

using namespace etde::dds;
using Json = nlohmann::ordered_json;

struct MonitorOptions {
  bool plain = false;
  std::string events;
  std::string reports;
  std::string preview;
  std::string record;
  std::string truth;
  std::uint64_t until_frames = 0;
  double duration_s = 0;
  double idle_exit_s = 0;
  bool require_detections = false;
  int foxglove_port = -1;  // -1: no Foxglove server
};

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}
std::string Opt(const std::optional<double>& v, const char* format, double scale = 1.0) {
  return v ? Fmt(format, *v * scale) : std::string("  —  ");
}

// One line per feature estimate, in human units (degrees, metres).
template <typename Estimate>
std::string DescribeEstimate(const char* name, const Estimate& e) {
  return std::string(name) + ": theta " + Opt(e.theta, "%7.1f°", 180.0 / M_PI) + "  radius " +
         Opt(e.radius, "%.3f m") + "  distance " + Opt(e.distance, "%.3f m") + "  length " +
         Opt(e.length, "%.3f m");
}

// A tracked value as "v ± σ" in human units, or a dash.
std::string PlusMinus(const etde::TrackedValue& v, const char* format, double scale = 1.0) {
  if (!v.known) return "—";
  return Fmt(format, v.value * scale) + " ± " + Fmt(format, v.sigma * scale);
}

// One line per track: distance to go (to S_E / O_T) and the fused parameters with σ.
std::string DescribeTrack(const etde::FeatureTrack& t) {
  return "#" + std::to_string(t.id) + " " + std::string(etde::ToString(t.kind)) + " (" +
         std::string(etde::ToString(t.status)) + ", " + std::to_string(t.detections) +
         " det.): to go " + PlusMinus(t.distance, "%.3f") + " m  theta " +
         PlusMinus(t.theta, "%.1f", 180.0 / M_PI) + "°  radius " + PlusMinus(t.radius, "%.3f") +
         " m  length " + PlusMinus(t.length, "%.3f") + " m";
}

class EventLog {
 public:
  explicit EventLog(const std::string& path) {
    if (!path.empty()) {
      file_.open(path);
      if (!file_) throw etde::io::IoError(path + ": cannot write the event log");
    }
  }
  void Write(Json event, bool plain) {
    event["t"] = static_cast<double>(RealtimeNs()) * 1e-9;
    // A peer's strings (component names, details) need not be UTF-8: replaced, not thrown
    // on (found by tests/fuzz, target dds_sample: a Health sample stopped the monitor).
    const std::string line = event.dump(-1, ' ', false, Json::error_handler_t::replace);
    if (file_.is_open()) etde::io::WriteLineFlushed(file_, line);  // line-complete
    if (plain) std::printf("event %s\n", line.c_str());
  }

 private:
  std::ofstream file_;
};

// Ground truth of one frame: the features ahead (etde-camera --truth / etde-sim's file).
struct TruthFeature {
  std::string kind;
  int segment = 0;
  double distance_m = 0, theta_deg = 0, radius_m = 0, length_m = 0;
};

std::map<std::uint64_t, std::vector<TruthFeature>> ReadTruth(const std::string& path) {
  std::map<std::uint64_t, std::vector<TruthFeature>> truth;
  std::ifstream in(path);
  if (!in) throw etde::io::IoError(path + ": cannot read the ground truth");
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      auto& list = truth[j.at("frame").get<std::uint64_t>()];
      for (const auto& f : j.at("features")) {
        list.push_back({f.at("kind").get<std::string>(), f.at("segment").get<int>(),
                        f.at("distance_m").get<double>(), f.at("theta_deg").get<double>(),
                        f.at("radius_m").get<double>(), f.at("length_m").get<double>()});
      }
    } catch (const nlohmann::json::exception& e) {
      throw etde::io::IoError(path + ":" + std::to_string(line_no) + ": " + e.what());
    }
  }
  return truth;
}

struct Accumulated {
  double sum = 0;
  int n = 0;
  void Add(const std::optional<double>& v) {
    if (v && std::isfinite(*v)) {
      sum += *v;
      ++n;
    }
  }
  std::string Mean(const char* format, double scale = 1.0) const {
    return n > 0 ? Fmt(format, sum / n * scale) : std::string("—");
  }
};

// Per feature: first detection (report of its kind while it is still ahead), mean estimates
// over the frames that detected it before its start.
struct FeatureSummary {
  TruthFeature truth;  // as seen at its first detection (or the first frame listing it)
  bool detected = false;
  std::uint64_t first_frame = 0;
  double detected_at_m = 0;  // true Δx at the first detection
  int frames = 0;
  Accumulated theta, radius, length, distance_error;
};

// Returns whether every feature was detected.
bool PrintSummary(const std::map<std::uint64_t, etde::FrameReport>& reports,
                  const std::map<std::uint64_t, std::vector<TruthFeature>>& truth) {
  std::map<int, FeatureSummary> features;
  for (const auto& [frame, list] : truth) {
    for (const TruthFeature& f : list) {
      auto [it, inserted] = features.try_emplace(f.segment);
      if (inserted) it->second.truth = f;
      FeatureSummary& s = it->second;
      const auto r = reports.find(frame);
      if (r == reports.end() || f.distance_m <= 0) continue;
      const etde::FrameReport& rep = r->second;
      const bool elbow = f.kind == "elbow";
      if (rep.pipe_type != (elbow ? etde::PipeType::kElbow : etde::PipeType::kTee)) continue;
      // Only the nearest feature of its kind is attributed (the report holds one of each).
      bool nearest = true;
      for (const TruthFeature& g : list) {
        if (g.kind == f.kind && g.distance_m > 0 && g.distance_m < f.distance_m) nearest = false;
      }
      if (!nearest) continue;
      if (!s.detected) {
        s.detected = true;
        s.first_frame = frame;
        s.detected_at_m = f.distance_m;
        s.truth = f;
      }
      ++s.frames;
      if (elbow && rep.elbow) {
        s.theta.Add(rep.elbow->theta);
        s.radius.Add(rep.elbow->radius);
        s.length.Add(rep.elbow->length);
        if (rep.elbow->distance) s.distance_error.Add(*rep.elbow->distance - f.distance_m);
      } else if (!elbow && rep.tee) {
        s.theta.Add(rep.tee->theta);
        s.radius.Add(rep.tee->radius);
        s.length.Add(rep.tee->length);
        if (rep.tee->distance) s.distance_error.Add(*rep.tee->distance - f.distance_m);
      }
    }
  }
  std::printf("\n== summary: %zu reports, %zu features ==\n", reports.size(), features.size());
  std::printf("%-6s %-4s %-9s %-12s %-16s %-18s %-18s %-10s\n", "kind", "seg", "detected",
              "at (m before)", "theta est/true", "radius est/true m", "length est/true m",
              "dist err m");
  bool all = !features.empty();
  for (const auto& [seg, s] : features) {
    all = all && s.detected;
    const TruthFeature& t = s.truth;
    std::printf("%-6s %-4d %-9s %-12s %-16s %-18s %-18s %-10s\n", t.kind.c_str(), seg,
                s.detected ? ("#" + std::to_string(s.first_frame)).c_str() : "NO",
                s.detected ? Fmt("%.2f", s.detected_at_m).c_str() : "—",
                (s.theta.Mean("%.1f", 180.0 / M_PI) + "/" + Fmt("%.1f", t.theta_deg)).c_str(),
                (s.radius.Mean("%.3f") + "/" + Fmt("%.3f", t.radius_m)).c_str(),
                (s.length.Mean("%.3f") + "/" + Fmt("%.3f", t.length_m)).c_str(),
                s.distance_error.Mean("%+.3f").c_str());
  }
  std::printf("%s\n", all ? "every feature detected" : "NOT every feature was detected");
  return all;
}

struct ComponentView {
  etde_msg_Health health{};
  std::int64_t received_ns = 0;
};

// What the surface knows of etde/preview: samples so far, the last one's size and frame.
struct PreviewView {
  std::uint64_t received = 0;
  std::uint64_t frame = 0;
  std::size_t points = 0;
  std::uint32_t band_points = 0;
  std::int64_t first_ns = 0, last_ns = 0;  // monotonic arrival of the first and last sample
  // Samples per second over the run so far (0 before the second sample).
  double RateHz() const {
    return received > 1 && last_ns > first_ns ? static_cast<double>(received - 1) /
                                                    (static_cast<double>(last_ns - first_ns) * 1e-9)
                                              : 0.0;
  }
};

// Gaps in the report stream (frame indices that never arrived between two that did).
struct GapTracker {
  bool has_last = false;
  std::uint64_t last = 0;
  std::uint64_t missed = 0;  // reports missed since start
};

void DrawScreen(const std::optional<etde::FrameReport>& last, double latency_ms,
                const std::optional<etde::FeatureTracks>& tracks,
                const std::vector<std::string>& detections,
                const std::map<std::string, ComponentView>& components, std::uint64_t received,
                std::uint64_t degraded, std::uint64_t missed, const PreviewView& preview) {
  std::printf("\033[H\033[2J");
  std::printf("etde-monitor — surface station        reports %llu (degraded %llu, missed %llu)\n",
              static_cast<unsigned long long>(received), static_cast<unsigned long long>(degraded),
              static_cast<unsigned long long>(missed));
  if (preview.received > 0) {
    std::printf("preview: frame %llu, %zu of %u band points, %.2f Hz, %.1f s ago\n\n",
                static_cast<unsigned long long>(preview.frame), preview.points, preview.band_points,
                preview.RateHz(), static_cast<double>(MonotonicNs() - preview.last_ns) * 1e-9);
  } else {
    std::printf("preview: none yet\n\n");
  }
  if (last) {
    const etde::FrameReport& r = *last;
    std::printf("frame %llu   odometer %.2f m   latency %.1f ms   %s%s\n",
                static_cast<unsigned long long>(r.frame_index), r.odometer_m, latency_ms,
                std::string(etde::ToString(r.pipe_type)).c_str(),
                r.degraded ? "   [DEGRADED]" : "");
    const etde::PipePose& p = r.pose.pose;
    if (r.pose.ok()) {
      std::printf("pose: D %.3f/%.3f m  roll %.1f°  pitch %.2f°  yaw %.2f°  dy %.3f  dz %.3f m%s\n",
                  p.d_max, p.d_min, etde::RadToDeg(p.roll), etde::RadToDeg(p.pitch),
                  etde::RadToDeg(p.yaw), p.dy, p.dz,
                  r.pose_held
                      ? (r.bend.state == etde::BendState::kInside ? "  (carried through the bend)"
                                                                  : "  (held before the elbow)")
                      : "");
    } else {
      std::printf("pose: not trusted (%s)\n", std::string(etde::ToString(r.pose.status)).c_str());
    }
    std::printf("%s\n", r.elbow ? DescribeEstimate("elbow", *r.elbow).c_str() : "elbow: (missing)");
    std::printf("%s\n", r.tee ? DescribeEstimate("tee  ", *r.tee).c_str() : "tee  : (missing)");
    if (r.bend.state != etde::BendState::kNone) {
      auto m = [](const std::optional<double>& v) {
        return v ? Fmt("%.2f m", *v) : std::string("?");
      };
      std::printf("bend : %s  to S_E %s  arc %s  remaining %s  l_E %s\n",
                  std::string(etde::ToString(r.bend.state)).c_str(),
                  m(r.bend.start_distance_m).c_str(), m(r.bend.arc_m).c_str(),
                  m(r.bend.remaining_m).c_str(), m(r.bend.length).c_str());
    }
  } else {
    std::printf("waiting for reports...\n");
  }
  std::printf("\ntracked features (etde/feature):\n");
  if (!tracks || tracks->count == 0) std::printf("  none\n");
  for (int i = 0; tracks && i < tracks->count; ++i)
    std::printf("  %s\n", DescribeTrack(tracks->tracks[static_cast<std::size_t>(i)]).c_str());
  std::printf("\ndetections:\n");
  const std::size_t first = detections.size() > 8 ? detections.size() - 8 : 0;
  for (std::size_t i = first; i < detections.size(); ++i)
    std::printf("  %s\n", detections[i].c_str());
  // "qos refused": peers refused for incompatible QoS, requested/offered, and the last policy.
  std::printf("\n%-8s %-9s %7s %8s %8s %8s %6s %6s %6s %6s %5s %-20s %s\n", "comp", "state", "rate",
              "p50 ms", "p99 ms", "max ms", "dlmiss", "lvlost", "drop", "reject", "late",
              "qos refused", "detail");
  for (const auto& [name, c] : components) {
    const etde_msg_Health& h = c.health;
    char refused[64] = "-";
    if (h.requested_incompatible_qos + h.offered_incompatible_qos > 0) {
      std::snprintf(refused, sizeof refused, "%llu/%llu %s",
                    static_cast<unsigned long long>(h.requested_incompatible_qos),
                    static_cast<unsigned long long>(h.offered_incompatible_qos),
                    std::string(QosPolicyName(h.last_incompatible_policy)).c_str());
    }
    std::printf("%-8s %-9s %7.1f %8.2f %8.2f %8.2f %6llu %6llu %6llu %6llu %5llu %-20s %s\n",
                name.c_str(), std::string(StateName(h.state)).c_str(), h.frame_rate_hz,
                h.processing_p50_s * 1e3, h.processing_p99_s * 1e3, h.processing_max_s * 1e3,
                static_cast<unsigned long long>(h.deadline_missed),
                static_cast<unsigned long long>(h.liveliness_lost),
                static_cast<unsigned long long>(h.dropped),
                static_cast<unsigned long long>(h.rejected),
                static_cast<unsigned long long>(h.late), refused, h.detail);
  }
  std::fflush(stdout);
}

int RunMonitor(const CommonOptions& common, const MonitorOptions& o) {
  const etde::Params params = common.LoadParams();
  if (common.print_qos) {
    PrintQosTable(FramePeriod(params));
    return 0;
  }
  InstallStopHandlers();
  const bool plain = o.plain || isatty(STDOUT_FILENO) == 0;
  EventLog events(o.events);
  std::ofstream reports_file;
  if (!o.reports.empty()) {
    reports_file.open(o.reports);
    if (!reports_file) throw etde::io::IoError(o.reports + ": cannot write the reports");
  }
  std::ofstream preview_file;
  if (!o.preview.empty()) {
    preview_file.open(o.preview);
    if (!preview_file) throw etde::io::IoError(o.preview + ": cannot write the preview");
  }
  // --record: the Foxglove channels as MCAP, log time = receipt (CLOCK_REALTIME); a chunk per
  // second at most, so a monitor killed mid-run leaves FILE.partial short of the last second.
  std::optional<etde::foxglove::Recording> recording;
  if (!o.record.empty()) {
    etde::foxglove::McapOptions mcap;
    mcap.chunk_interval_ns = 1000000000;
    recording.emplace(o.record, mcap);
  }

  RetainFreedMemory();  // reports, tracks and previews from a heap touched once (scheduling.h)
  PrefaultHeap(16u * 1024 * 1024);
  Participant participant(common.Domain(), FramePeriod(params));
  const dds_entity_t report_reader = participant.CreateReader(Topic::kReport);
  const dds_entity_t health_reader = participant.CreateReader(Topic::kHealth);
  const dds_entity_t feature_reader = participant.CreateReader(Topic::kFeature);
  const dds_entity_t preview_reader = participant.CreateReader(Topic::kPreview);
  // The monitor's own health: reports taken, and peers its readers refused (incompatible QoS).
  // A subscribe-only identity (DDS Security, deploy/security) may not publish etde/health: the
  // monitor then runs without it and says so.
  std::optional<HealthReporter> own_health;
  try {
    own_health.emplace(participant, "monitor");
  } catch (const DdsError& e) {
    std::fprintf(stderr, "etde-monitor: not publishing its own health (%s); going on without it\n",
                 e.what());
  }
  // Phase: the live Foxglove server (Foxglove, Lichtblick, the status page at /), on its own
  // thread; publishing to it never waits for a client.
  std::optional<etde::foxglove::WsServer> foxglove;
  if (o.foxglove_port >= 0) {
    etde::foxglove::WsServerOptions fo;
    fo.port = static_cast<std::uint16_t>(o.foxglove_port);
    fo.name = "etde-monitor";
    fo.status_page = std::string(etde::foxglove::StatusPageHtml());
    foxglove.emplace(etde::foxglove::Channels(), fo);
    std::printf(
        "foxglove port=%u (ws://HOST:%u foxglove.websocket.v1, status page http://HOST:%u/)\n",
        foxglove->port(), foxglove->port(), foxglove->port());
    std::fflush(stdout);
  }
  // The Foxglove channels' two sinks, the recording (every channel) and the live server (the
  // channels a client subscribed to): a message is encoded once, and only if one of them takes
  // it; both get it with the same log time (receipt, CLOCK_REALTIME).
  using etde::foxglove::Channel;
  auto live_wants = [&](Channel c) {
    return foxglove && foxglove->HasSubscribers(static_cast<std::size_t>(c));
  };
  auto wants = [&](Channel c) { return recording.has_value() || live_wants(c); };
  auto put = [&](Channel c, std::string message) {
    const std::int64_t now_ns = RealtimeNs();
    if (recording) recording->Write(c, static_cast<std::uint64_t>(now_ns), message);
    if (live_wants(c)) foxglove->Publish(static_cast<std::size_t>(c), now_ns, std::move(message));
  };
  auto send = [&](Channel c, const auto& encode) {
    if (wants(c)) put(c, encode());
  };
  ReaderWaitSet waitset(participant.handle(),
                        {report_reader, health_reader, feature_reader, preview_reader});
  if (!plain) std::printf("\033[?25l");  // hide the cursor while redrawing

  etde_msg_FrameReport report_msg{};
  etde_msg_Health health_msg{};
  etde_msg_FeatureTracks feature_msg{};
  std::optional<etde::FeatureTracks> tracks;                // the latest
  std::map<std::uint32_t, etde::TrackStatus> track_status;  // for the track events
  etde_msg_PreviewCloud preview_msg{};
  PreviewView preview;
  GapTracker gaps;
  dds_sample_info_t info;
  std::map<std::uint64_t, etde::FrameReport> reports;  // kept for the summary
  std::map<std::string, ComponentView> components;
  std::vector<std::string> detections;
  std::optional<etde::FrameReport> last;
  etde::PipeType last_type = etde::PipeType::kStraight;
  bool last_degraded = false;
  std::uint64_t received = 0, degraded = 0;
  double latency_ms = 0;
  const std::int64_t start_ns = MonotonicNs();
  std::int64_t last_report_ns = 0, last_draw_ns = 0, last_status_ns = start_ns;

  while (!StopRequested()) {
    waitset.Wait(DDS_MSECS(50));
    const std::int64_t now = MonotonicNs();
    while (TakeNext(report_reader, &report_msg, info)) {
      if (!info.valid_data) continue;
      const std::int64_t t0 = MonotonicNs();
      const etde::FrameReport r = ReportFromWire(report_msg);
      ++received;
      // No silent gap: frame indices that never arrived between two that did are reported.
      if (gaps.has_last && r.frame_index > gaps.last + 1) {
        const std::uint64_t a = gaps.last + 1, b = r.frame_index - 1, n = b - a + 1;
        gaps.missed += n;
        if (own_health) own_health->CountDropped(n);
        events.Write({{"event", "missed_reports"},
                      {"count", n},
                      {"first_frame", a},
                      {"last_frame", b},
                      {"message", "missed " + std::to_string(n) + " reports (frames " +
                                      std::to_string(a) + ".." + std::to_string(b) + ")"}},
                     plain);
      } else if (gaps.has_last && r.frame_index <= gaps.last) {
        events.Write({{"event", "stream_restart"}, {"frame", r.frame_index}, {"after", gaps.last}},
                     plain);
      }
      gaps.has_last = true;
      gaps.last = r.frame_index;
      if (r.degraded) ++degraded;
      last_report_ns = now;
      latency_ms = static_cast<double>(RealtimeNs() - report_msg.publish_ns) * 1e-6;
      if (reports_file.is_open()) {
        Json j = etde::offline::ReportToJson(r);
        j["degraded"] = r.degraded;
        j["pose_held"] = r.pose_held;
        // Camera publish -> here (CLOCK_REALTIME on both: same host, or PTP/NTP across boards).
        j["latency_ms"] = latency_ms;
        j["received_ns"] = RealtimeNs();
        // A line per report as it arrives (others follow the file), line-complete.
        etde::io::WriteLineFlushed(reports_file, j.dump());
      }
      if (r.pipe_type != last_type) {
        Json e = {{"event", r.pipe_type == etde::PipeType::kStraight ? "feature_end" : "detected"},
                  {"frame", r.frame_index},
                  {"odometer_m", r.odometer_m},
                  {"from", std::string(etde::ToString(last_type))},
                  {"pipe_type", std::string(etde::ToString(r.pipe_type))}};
        const Json j = etde::offline::ReportToJson(r);
        if (r.pipe_type == etde::PipeType::kElbow) e["elbow"] = j["elbow"];
        if (r.pipe_type == etde::PipeType::kTee) e["tee"] = j["tee"];
        if (r.pipe_type != etde::PipeType::kStraight) {
          const std::string what = r.pipe_type == etde::PipeType::kElbow
                                       ? DescribeEstimate("elbow", *r.elbow)
                                       : DescribeEstimate("tee", *r.tee);
          if (detections.size() >= 8) detections.erase(detections.begin());  // as shown
          detections.push_back("frame " + std::to_string(r.frame_index) + " @ " +
                               Fmt("%.2f m", r.odometer_m) + "  " + what);
        }
        events.Write(e, plain);
        last_type = r.pipe_type;
      }
      if (r.degraded != last_degraded) {
        events.Write({{"event", r.degraded ? "degraded" : "complete"},
                      {"frame", r.frame_index},
                      {"elbow_present", r.elbow.has_value()},
                      {"tee_present", r.tee.has_value()}},
                     plain);
        last_degraded = r.degraded;
      }
      etde::foxglove::EmitReport(r, tracks.value_or(etde::FeatureTracks{}), wants, put);
      // Kept for --truth's summary only: a monitor on the surface runs for hours.
      if (!o.truth.empty()) reports[r.frame_index] = r;
      last = r;
      if (own_health) own_health->RecordProcessing(static_cast<double>(MonotonicNs() - t0) * 1e-9);
    }
    while (TakeNext(feature_reader, &feature_msg, info)) {
      if (!info.valid_data) continue;
      tracks = TracksFromWire(feature_msg);
      send(Channel::kTracks, [&] { return etde::foxglove::EncodeTracks(*tracks); });
      // An event when a track opens, is confirmed or closes.
      for (int i = 0; i < tracks->count; ++i) {
        const etde::FeatureTrack& t = tracks->tracks[static_cast<std::size_t>(i)];
        const auto it = track_status.find(t.id);
        if (it != track_status.end() && it->second == t.status) continue;
        track_status[t.id] = t.status;
        Json e = {
            {"event", "track"}, {"frame", tracks->frame_index}, {"odometer_m", tracks->odometer_m}};
        e["track"] = etde::offline::TracksToJson(*tracks)[static_cast<std::size_t>(i)];
        events.Write(e, plain);
        if (t.status == etde::TrackStatus::kClosed) track_status.erase(t.id);
      }
    }
    while (TakeNext(health_reader, &health_msg, info)) {
      if (!info.valid_data) continue;
      ComponentView& c = components[health_msg.component];
      // An event per state change, and per peer refused for incompatible QoS (which need not
      // change the state: a component already DEGRADED stays so).
      if (c.received_ns == 0 || c.health.state != health_msg.state ||
          c.health.requested_incompatible_qos != health_msg.requested_incompatible_qos ||
          c.health.offered_incompatible_qos != health_msg.offered_incompatible_qos) {
        Json e = {{"event", "health"}};
        e.update(HealthToJson(health_msg));
        events.Write(e, plain);
      }
      c.health = health_msg;
      c.received_ns = now;
      if (wants(Channel::kHealth)) {
        std::vector<Json> rows;  // the latest of every component, in order of name
        for (const auto& [name, view] : components) rows.push_back(HealthToJson(view.health));
        send(Channel::kHealth, [&] { return etde::foxglove::EncodeHealth(rows); });
      }
    }
    while (TakeNext(preview_reader, &preview_msg, info)) {
      if (!info.valid_data) continue;
      if (preview_msg.xyzi._length % 4 != 0) {
        if (own_health) {
          own_health->CountRejected();
          own_health->ReportProblem("rejected preview of frame " +
                                    std::to_string(preview_msg.frame_index) +
                                    ": point data not a multiple of 4 floats");
        }
        continue;
      }
      const etde::PreviewCloud p = PreviewFromWire(preview_msg);
      if (preview.received == 0) preview.first_ns = now;
      ++preview.received;
      preview.last_ns = now;
      preview.frame = p.frame_index;
      preview.points = p.points.size();
      preview.band_points = p.band_points;
      send(Channel::kPreview, [&] { return etde::foxglove::EncodePreview(p); });
      if (preview_file.is_open()) {
        etde::io::WriteLineFlushed(preview_file, etde::offline::PreviewToJson(p).dump());
      }
    }
    if (own_health) own_health->Poll();
    if (!plain && now - last_draw_ns > 250000000) {
      DrawScreen(last, latency_ms, tracks, detections, components, received, degraded, gaps.missed,
                 preview);
      last_draw_ns = now;
    } else if (plain && now - last_status_ns > 1000000000) {
      std::printf(
          "status reports=%llu degraded=%llu missed=%llu previews=%llu preview_points=%zu "
          "last_frame=%lld type=%s latency_ms=%.1f tracks=%d\n",
          static_cast<unsigned long long>(received), static_cast<unsigned long long>(degraded),
          static_cast<unsigned long long>(gaps.missed),
          static_cast<unsigned long long>(preview.received), preview.points,
          last ? static_cast<long long>(last->frame_index) : -1LL,
          last ? std::string(etde::ToString(last->pipe_type)).c_str() : "-", latency_ms,
          tracks ? tracks->count : 0);
      for (int i = 0; tracks && i < tracks->count; ++i)
        std::printf("track %s\n",
                    DescribeTrack(tracks->tracks[static_cast<std::size_t>(i)]).c_str());
      if (foxglove) {
        const etde::foxglove::WsServerStats f = foxglove->Stats();
        std::printf(
            "foxglove clients=%llu connections=%llu sent=%llu sent_bytes=%llu dropped=%llu "
            "slow_disconnects=%llu protocol_errors=%llu\n",
            static_cast<unsigned long long>(f.clients),
            static_cast<unsigned long long>(f.connections),
            static_cast<unsigned long long>(f.messages_sent),
            static_cast<unsigned long long>(f.bytes_sent),
            static_cast<unsigned long long>(f.messages_dropped),
            static_cast<unsigned long long>(f.slow_disconnects),
            static_cast<unsigned long long>(f.protocol_errors));
      }
      std::fflush(stdout);
      last_status_ns = now;
    }
    if (o.until_frames > 0 && received >= o.until_frames) break;
    if (o.duration_s > 0 && static_cast<double>(now - start_ns) * 1e-9 >= o.duration_s) break;
    if (o.idle_exit_s > 0 && received > 0 &&
        static_cast<double>(now - last_report_ns) * 1e-9 >= o.idle_exit_s) {
      break;
    }
  }
  if (!plain) {
    DrawScreen(last, latency_ms, tracks, detections, components, received, degraded, gaps.missed,
               preview);
    std::printf("\033[?25h");
  }
  if (own_health) own_health->PublishStopping();
  if (recording) recording->Close();  // summary and index; FILE.partial renamed to FILE
  dds_sample_free(&report_msg, &etde_msg_FrameReport_desc, DDS_FREE_CONTENTS);
  dds_sample_free(&feature_msg, &etde_msg_FeatureTracks_desc, DDS_FREE_CONTENTS);
  dds_sample_free(&preview_msg, &etde_msg_PreviewCloud_desc, DDS_FREE_CONTENTS);
  bool all_detected = true;
  if (!o.truth.empty()) all_detected = PrintSummary(reports, ReadTruth(o.truth));
  std::fflush(stdout);
  return o.require_detections && !all_detected ? etde::io::kExitRuntimeError : etde::io::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-monitor: surface station. Live view of etde/report, etde/feature (tracked features:\n"
      "distance to go, parameters ± σ), etde/health and etde/preview; events (detections, state\n"
      "changes, missed reports) as JSON Lines; with --truth a detection summary against ground\n"
      "truth."};
  CommonOptions common;
  AddCommonOptions(app, common);
  MonitorOptions o;
  app.add_flag("--plain", o.plain, "line mode (also when stdout is not a terminal)");
  app.add_option("--events", o.events, "write detections and state changes to FILE (JSON Lines)");
  app.add_option(
      "--reports", o.reports,
      "write every report to FILE (offline-results JSON Lines + \"degraded\", \"pose_held\",\n"
      "\"latency_ms\" camera publish -> receipt, \"received_ns\" CLOCK_REALTIME)");
  app.add_option("--preview", o.preview,
                 "write every etde/preview sample to FILE (JSON Lines, docs/conventions.md "
                 "\"Preview lines\")");
  app.add_option(
      "--record", o.record,
      "record reports, tracks, health, preview, scene and transform to FILE as MCAP\n"
      "(docs/conventions.md \"Foxglove channels\"; FILE.partial until the monitor stops)");
  app.add_option("--truth", o.truth,
                 "ground truth JSON Lines (etde-camera --truth): print a summary at the end");
  app.add_flag("--require-detections", o.require_detections,
               "with --truth: exit 1 unless every feature was detected");
  app.add_option("--until-frames", o.until_frames, "stop after N reports");
  app.add_option("--duration", o.duration_s, "stop after S seconds");
  app.add_option("--idle-exit", o.idle_exit_s, "stop S seconds after the last report");
  app.add_option("--foxglove", o.foxglove_port,
                 "serve Foxglove / Lichtblick (WebSocket, foxglove.websocket.v1) and the browser\n"
                 "status page (http://HOST:PORT/) on PORT (0: a free port, printed)")
      ->check(CLI::Range(0, 65535));
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  return etde::io::RunReportingErrors("etde-monitor", [&] { return RunMonitor(common, o); });
}
