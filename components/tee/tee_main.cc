// etde-tee: the paper's TDE process (§5, Fig. 14). Takes the tee work items ETDE extracts
// from each frame, runs tee detection (§4.2) and estimation (§4.4), publishes the estimate.
#include <CLI/CLI.hpp>

#include "etde/dds/estimator_process.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"
#include "etde/tee_estimator.h"

namespace {

struct TeePath {
  static constexpr const char* kComponent = "tee";
  static constexpr etde::dds::Topic kWorkTopic = etde::dds::Topic::kTeeWork;
  static constexpr etde::dds::Topic kEstimateTopic = etde::dds::Topic::kTeeEstimate;
  using Estimator = etde::TeeEstimator;
  using WorkItem = etde::TeeWorkItem;
  using WireWorkItem = etde_msg_TeeWorkItem;
  using WireEstimate = etde_msg_TeeEstimate;
  static const dds_topic_descriptor_t& WorkDescriptor() { return etde_msg_TeeWorkItem_desc; }
  static void ToWire(const etde::TeeEstimate& e, WireEstimate& msg) {
    etde::dds::TeeToWire(e, msg);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-tee: TDE, tee detection and estimation (§4.2, §4.4) over DDS.\n"
      "Reads etde/work/tee, publishes etde/estimate/tee and etde/health."};
  etde::dds::CommonOptions options;
  etde::dds::AddCommonOptions(app, options);
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  return etde::io::RunReportingErrors(
      "etde-tee", [&] { return etde::dds::RunEstimatorProcess<TeePath>(options); });
}
