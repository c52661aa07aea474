// etde-tether: the only etde process with a participant on the tether to the surface station.
// It reads etde/report, etde/feature (the tracked features), etde/health and etde/preview in
// the on-board domain and writes them, unchanged, in the tether domain (its own participant,
// bound to the tether interface by its own Cyclone profile). So no on-board writer ever has a
// remote reader behind the tether, and a slow, lossy or cut tether cannot reach etde-pose or the
// camera (deploy/README.md, "The tether cannot stall the PIG"):
//   - its on-board readers are reliable keep-last: Cyclone's receive thread acknowledges every
//     sample on arrival, whatever this process does next, so the on-board writers' histories
//     drain at on-board speed;
//   - its tether writers are reliable keep-last with the table's depths: Cyclone never
//     throttles a keep-last writer (its WHC high-water mark is unbounded and the oldest sample
//     is dropped even when unacknowledged; tests/dds preview_test.cc shows it), so dds_write
//     does not wait for the surface; if a write did fail, only this relay notices, and it
//     counts the sample as dropped in its health.
// Its own health ("tether") goes out on-board and, relayed like every other, to the surface.
// It runs at ordinary priority (nice 10): retransmitting into a lossy tether costs CPU, and on
// the camera board that CPU belongs to the frame path (SCHED_FIFO) first.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "etde/dds/clock.h"
#include "etde/dds/health.h"
#include "etde/dds/options.h"
#include "etde/dds/participant.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/scheduling.h"
#include "etde/dds/signals.h"
#include "etde/dds/writer_stats.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde_msgs.h"

namespace {

using namespace etde::dds;

struct TetherOptions {
  std::string tether_config;
  int tether_domain = -1;
  std::string sched = "nice:10";
};

// One topic relayed: reader on-board, writer on the tether, a reused sample.
template <typename Sample>
struct Relay {
  dds_entity_t in = 0;
  dds_entity_t out = 0;
  const dds_topic_descriptor_t* descriptor = nullptr;
  Sample sample{};
  std::uint64_t relayed = 0;
  std::uint64_t dropped = 0;
  double max_write_s = 0;

  Relay(Participant& onboard, Participant& tether, Topic topic, const dds_topic_descriptor_t* d)
      : in(onboard.CreateReader(topic)), out(tether.CreateWriter(topic)), descriptor(d) {}
  ~Relay() { dds_sample_free(&sample, descriptor, DDS_FREE_CONTENTS); }
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  // Forwards whatever has arrived; returns how many samples it wrote.
  int Pump(HealthReporter& health) {
    int n = 0;
    dds_sample_info_t info;
    while (TakeNext(in, &sample, info)) {
      if (!info.valid_data) continue;
      const std::int64_t t0 = MonotonicNs();
      const dds_return_t rc = dds_write(out, &sample);
      const double s = static_cast<double>(MonotonicNs() - t0) * 1e-9;
      if (s > max_write_s) max_write_s = s;
      if (rc < 0) {
        ++dropped;
        health.CountDropped();
        health.ReportProblem(std::string("tether write failed: ") + dds_strretcode(rc));
      } else {
        ++relayed;
        ++n;
      }
      health.RecordProcessing(s);
    }
    return n;
  }
};

// A configuration string for dds_create_domain: a file path becomes file://PATH.
std::string ConfigUri(const std::string& config) {
  if (config.rfind("file://", 0) == 0 || config.rfind("<", 0) == 0) return config;
  return "file://" + config;
}

int RunTether(const CommonOptions& common, const TetherOptions& o) {
  const etde::Params params = common.LoadParams();
  const double period = FramePeriod(params);
  if (common.print_qos) {
    PrintQosTable(period);
    return 0;
  }
  const int onboard_domain = common.Domain();
  if (o.tether_domain < 0) {
    throw etde::io::ConfigError("--tether-domain ID is required (the tether network's domain)");
  }
  if (o.tether_domain == onboard_domain || (onboard_domain < 0 && o.tether_domain == 0)) {
    throw etde::io::ConfigError(
        "--tether-domain " + std::to_string(o.tether_domain) +
        " is the on-board domain: the tether needs a domain of its own (deploy/hosts.yaml)");
  }
  // Not on the frame path: below it, whatever the launcher gave the board's processes (before
  // any participant, so Cyclone's threads inherit it).
  if (const std::string err = ApplyScheduling(ParseScheduling(o.sched)); !err.empty()) {
    std::fprintf(stderr, "etde-tether: warning: --sched %s: %s\n", o.sched.c_str(), err.c_str());
  }
  InstallStopHandlers();
  Participant onboard(onboard_domain, period);
  // The tether domain gets its own profile (the tether interface, its peers); the on-board
  // participant's is CYCLONEDDS_URI's.
  const dds_entity_t tether_domain = dds_create_domain(static_cast<dds_domainid_t>(o.tether_domain),
                                                       ConfigUri(o.tether_config).c_str());
  Check(tether_domain, "creating the tether domain from " + o.tether_config);
  int rc = etde::io::kExitOk;
  {
    Participant tether(o.tether_domain, period);
    HealthReporter health(onboard, "tether");
    Relay<etde_msg_FrameReport> reports(onboard, tether, Topic::kReport,
                                        &etde_msg_FrameReport_desc);
    Relay<etde_msg_FeatureTracks> features(onboard, tether, Topic::kFeature,
                                           &etde_msg_FeatureTracks_desc);
    Relay<etde_msg_Health> healths(onboard, tether, Topic::kHealth, &etde_msg_Health_desc);
    Relay<etde_msg_PreviewCloud> previews(onboard, tether, Topic::kPreview,
                                          &etde_msg_PreviewCloud_desc);
    health.Watch(reports.in, true, "reports");
    ReaderWaitSet waitset(onboard.handle(), {reports.in, features.in, healths.in, previews.in});
    while (!StopRequested()) {
      waitset.Wait(DDS_MSECS(50));
      reports.Pump(health);
      features.Pump(health);
      healths.Pump(health);
      previews.Pump(health);
      health.Poll();
    }
    health.PublishStopping();
    healths.Pump(health);  // our own STOPPING, so the surface sees it
    std::fprintf(
        stderr,
        "etde-tether: reports relayed=%llu dropped=%llu max_write_ms=%.3f; features relayed=%llu "
        "dropped=%llu max_write_ms=%.3f; health relayed=%llu dropped=%llu max_write_ms=%.3f; "
        "preview relayed=%llu dropped=%llu max_write_ms=%.3f; report writer: %s\n",
        static_cast<unsigned long long>(reports.relayed),
        static_cast<unsigned long long>(reports.dropped), reports.max_write_s * 1e3,
        static_cast<unsigned long long>(features.relayed),
        static_cast<unsigned long long>(features.dropped), features.max_write_s * 1e3,
        static_cast<unsigned long long>(healths.relayed),
        static_cast<unsigned long long>(healths.dropped), healths.max_write_s * 1e3,
        static_cast<unsigned long long>(previews.relayed),
        static_cast<unsigned long long>(previews.dropped), previews.max_write_s * 1e3,
        FormatWriterStats(ReadWriterStats(reports.out)).c_str());
  }
  dds_delete(tether_domain);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-tether: relays etde/report, etde/feature, etde/health and etde/preview from the\n"
      "on-board domain (CYCLONEDDS_URI, --domain) to the surface station's tether domain\n"
      "(--tether-config, --tether-domain), so no on-board writer has a reader behind the tether\n"
      "and the tether cannot stall the PIG."};
  CommonOptions common;
  AddCommonOptions(app, common);
  TetherOptions o;
  app.add_option("--tether-config", o.tether_config,
                 "Cyclone profile of the tether side (etde-deploy's <host>-tether.xml)")
      ->required();
  app.add_option("--tether-domain", o.tether_domain, "the tether network's DDS domain id")
      ->check(CLI::Range(0, 230));
  app.add_option("--sched", o.sched,
                 "its own scheduling: none | nice:N | fifo:PRIO | rr:PRIO (default nice:10, below "
                 "the frame path's SCHED_FIFO: the relay never takes a CPU from it)");
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  return etde::io::RunReportingErrors("etde-tether", [&] { return RunTether(common, o); });
}
