// etde-elbow: the paper's EDE process (§5, Fig. 14). Takes the elbow work items ETDE extracts
// from each frame, runs elbow detection (§4.2) and estimation (§4.3), publishes the estimate.
#include <CLI/CLI.hpp>

#include "etde/dds/estimator_process.h"
#include "etde/elbow_estimator.h"
#include "etde/io/cli.h"
#include "etde/io/errors.h"

namespace {

struct ElbowPath {
  static constexpr const char* kComponent = "elbow";
  static constexpr etde::dds::Topic kWorkTopic = etde::dds::Topic::kElbowWork;
  static constexpr etde::dds::Topic kEstimateTopic = etde::dds::Topic::kElbowEstimate;
  using Estimator = etde::ElbowEstimator;
  using WorkItem = etde::ElbowWorkItem;
  using WireWorkItem = etde_msg_ElbowWorkItem;
  using WireEstimate = etde_msg_ElbowEstimate;
  static const dds_topic_descriptor_t& WorkDescriptor() { return etde_msg_ElbowWorkItem_desc; }
  static void ToWire(const etde::ElbowEstimate& e, WireEstimate& msg) {
    etde::dds::ElbowToWire(e, msg);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "etde-elbow: EDE, elbow detection and estimation (§4.2-§4.3) over DDS.\n"
      "Reads etde/work/elbow, publishes etde/estimate/elbow and etde/health."};
  etde::dds::CommonOptions options;
  etde::dds::AddCommonOptions(app, options);
  if (const auto rc = etde::io::ParseCommandLine(app, argc, argv)) return *rc;
  return etde::io::RunReportingErrors(
      "etde-elbow", [&] { return etde::dds::RunEstimatorProcess<ElbowPath>(options); });
}
