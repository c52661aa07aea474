// etde-tee: the paper's TDE process (§5, Fig. 14). Takes the tee work items ETDE extracts
// from each frame, runs tee detection (§4.2) and estimation (§4.4), publishes the estimate.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>

#include "etde/dds/clock.h"
#include "etde/dds/convert.h"
#include "etde/dds/health.h"
#include "etde/dds/options.h"
#include "etde/dds/participant.h"
#include "etde/dds/qos.h"
#include "etde/dds/reader_waitset.h"
#include "etde/dds/signals.h"
#include "etde/io/errors.h"
#include "etde/tee_estimator.h"

namespace {

int RunTee(const etde::dds::CommonOptions& options) {
  using namespace etde::dds;
  const etde::Params params = options.LoadParams();
  if (options.print_qos) {
    PrintQosTable(FramePeriod(params));
    return 0;
  }
  InstallStopHandlers();

  Participant participant(options.Domain(), FramePeriod(params));
  const dds_entity_t work_reader = participant.CreateReader(Topic::kTeeWork);
  const dds_entity_t estimate_writer = participant.CreateWriter(Topic::kTeeEstimate);
  HealthReporter health(participant, "tee");
  health.Watch(work_reader, true, "tee work items");
  health.Watch(estimate_writer, false, "tee estimates");
  ReaderWaitSet waitset(participant.handle(), {work_reader});

  etde::TeeEstimator estimator(params);
  etde::TeeWorkItem item;
  etde_msg_TeeWorkItem in{};  // reused: Cyclone grows its point buffer once
  etde_msg_TeeEstimate out{};
  dds_sample_info_t info;
  std::fprintf(stderr, "etde-tee: running (domain %d)\n", options.Domain());

  while (!StopRequested()) {
    waitset.Wait(DDS_MSECS(50));
    while (TakeNext(work_reader, &in, info)) {
      if (!info.valid_data) continue;
      const SampleCheck check = CheckWorkItem(in.header, in.xyzi);
      if (check != SampleCheck::kOk) {
        health.CountRejected();
        health.ReportProblem("rejected tee work item: " + std::string(ToString(check)));
        continue;
      }
      const std::int64_t t0 = MonotonicNs();
      WorkItemFromWire(in.header, in.xyzi, item.header, item.points);
      const etde::TeeEstimate& estimate = estimator.Process(item);  // §4.2, §4.4
      const double seconds = static_cast<double>(MonotonicNs() - t0) * 1e-9;
      TeeToWire(estimate, out);
      out.frame_index = in.header.frame_index;
      out.publish_ns = in.header.publish_ns;
      out.processing_s = seconds;
      Check(dds_write(estimate_writer, &out), "publishing a tee estimate");
      health.RecordProcessing(seconds);
    }
    health.Poll();
  }

  health.PublishStopping();
  dds_sample_free(&in, &etde_msg_TeeWorkItem_desc, DDS_FREE_CONTENTS);
  std::fprintf(stderr, "etde-tee: stopped\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-tee: TDE, tee detection and estimation (§4.2, §4.4) over DDS.\n"
      "Reads etde/work/tee, publishes etde/estimate/tee and etde/health."};
  etde::dds::CommonOptions options;
  etde::dds::AddCommonOptions(app, options);
  if (const int rc = etde::dds::ParseCommandLine(app, argc, argv); rc >= 0) return rc;
  return etde::io::RunReportingErrors("etde-tee", [&] { return RunTee(options); });
}
