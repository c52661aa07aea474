// etde-offline end to end on a small recording written from simulator frames: stdout holds
// exactly one JSON object per frame, in frame order, with the convention's keys, and each equals
// what an EtdePipeline in this process reports for the frames read back; the optical-frame copy
// of the recording gives the same results with --frame optical; errors give the house exit
// codes and leave stdout empty.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "etde/io/config.h"
#include "etde/io/recording.h"
#include "etde/offline/report_json.h"
#include "etde/pipeline.h"
#include "etde/process/run_command.h"
#include "etde/sim/scenario.h"
#include "etde/sim/simulator.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

Result RunOffline(const std::string& args, const fs::path& scratch) {
  const fs::path err_file = scratch / "stderr.txt";
  const std::string command =
      std::string(ETDE_OFFLINE_EXE) + " " + args + " 2>" + err_file.string();
  const etde::process::CommandResult run = etde::process::RunCommand(command);
  Result r;
  r.exit_code = run.exit_code;
  r.out = run.out;
  std::ifstream err(err_file);
  std::stringstream ss;
  ss << err.rdbuf();
  r.err = ss.str();
  return r;
}

using etde::process::Lines;

class OfflineCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = fs::temp_directory_path() / ("etde_offline_cli_" + std::to_string(getpid()));
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
    // Four frames approaching the prototype's elbow (S_E at station 6.0 m): 2.4 .. 0.9 m ahead.
    const etde::sim::Scenario scenario =
        etde::sim::LoadScenario(fs::path(ETDE_SOURCE_DIR) / "config/scenarios/prototype.yaml");
    params_ = etde::io::LoadParams(fs::path(ETDE_SOURCE_DIR) / "config/etde.yaml");
    const etde::sim::Simulator sim(scenario, params_.camera, 11);
    etde::io::RecordingWriter camera(scratch_ / "camera", etde::io::CloudFormat::kPcdBinary,
                                     etde::io::PointFrame::kCamera);
    etde::io::RecordingWriter optical(scratch_ / "optical", etde::io::CloudFormat::kPcdBinary,
                                      etde::io::PointFrame::kOptical);
    etde::Frame frame;
    etde::sim::FrameTruth truth;
    const double stations[] = {3.6, 4.1, 4.6, 5.1};
    for (std::uint64_t k = 0; k < 4; ++k) {
      sim.Render(stations[k], 3 * k + 5, frame, truth);  // indices 5, 8, 11, 14
      camera.Write(frame);
      optical.Write(frame);
    }
    camera.Close();
    optical.Close();
  }
  static void TearDownTestSuite() { fs::remove_all(scratch_); }

  static fs::path scratch_;
  static etde::Params params_;
};

fs::path OfflineCli::scratch_;
etde::Params OfflineCli::params_;

TEST_F(OfflineCli, PrintsOneConventionObjectPerFrameEqualToTheInProcessPipeline) {
  const Result r = RunOffline((scratch_ / "camera").string(), scratch_);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_FALSE(r.out.empty());
  EXPECT_EQ(r.out.back(), '\n');
  const std::vector<std::string> lines = Lines(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;

  etde::io::RecordingReader reader(scratch_ / "camera");
  etde::EtdePipeline pipeline(params_);
  etde::Frame frame;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    SCOPED_TRACE("line " + std::to_string(i));
    nlohmann::ordered_json j;
    ASSERT_NO_THROW(j = nlohmann::ordered_json::parse(lines[i])) << lines[i];
    std::vector<std::string> keys;
    for (const auto& [key, value] : j.items()) keys.push_back(key);
    EXPECT_EQ(keys, (std::vector<std::string>{"frame", "odometer_m", "pipe_type", "pose", "elbow",
                                              "tee", "bend", "tracks"}));
    EXPECT_EQ(j["frame"], 3 * i + 5);  // frame order, the recording's indices
    EXPECT_DOUBLE_EQ(j["odometer_m"].get<double>(), reader.meta(i).odometer_m);
    const std::string type = j["pipe_type"];
    EXPECT_TRUE(type == "straight" || type == "elbow" || type == "tee") << type;
    EXPECT_EQ(j["elbow"].is_object(), type == "elbow");
    EXPECT_EQ(j["tee"].is_object(), type == "tee");
    EXPECT_EQ(j["pose"].size(), 7u);

    reader.Read(i, frame);
    const etde::FrameReport& report = pipeline.Process(frame);
    const nlohmann::json expected =
        nlohmann::json::parse(etde::offline::ReportToJsonLine(report, pipeline.tracks()));
    EXPECT_EQ(etde::offline::CompareReportJson(nlohmann::json::parse(lines[i]), expected, 1e-9),
              "");
  }
}

TEST_F(OfflineCli, OpticalRecordingWithFrameOpticalGivesTheSameResults) {
  const Result camera = RunOffline((scratch_ / "camera").string(), scratch_);
  const Result optical = RunOffline((scratch_ / "optical").string() + " --frame optical", scratch_);
  ASSERT_EQ(camera.exit_code, 0) << camera.err;
  ASSERT_EQ(optical.exit_code, 0) << optical.err;
  const auto a = Lines(camera.out), b = Lines(optical.out);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_EQ(etde::offline::CompareReportJson(nlohmann::json::parse(a[i]),
                                               nlohmann::json::parse(b[i]), 1e-9),
              "");
}

TEST_F(OfflineCli, ErrorsGiveHouseExitCodesAndAnEmptyStdout) {
  Result r = RunOffline((scratch_ / "camera").string() + " --frame sideways", scratch_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("sideways"), std::string::npos) << r.err;

  r = RunOffline((scratch_ / "camera").string() + " --set pose.no_such_key=1", scratch_);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;

  r = RunOffline((scratch_ / "no_such_recording").string(), scratch_);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("no_such_recording"), std::string::npos) << r.err;

  r = RunOffline("", scratch_);  // RECORDING is required
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());

  r = RunOffline("--help", scratch_);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--frame"), std::string::npos);
}

}  // namespace
