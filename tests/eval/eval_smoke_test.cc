// End to end, briefly: the smoke suite through the simulator and the pipeline (RunCase), and
// the etde-eval executable (--json, --plot-dir, exit codes). Checks that the records follow the
// simulator's stations and truth, not how well the estimators do (the suites measure that).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "etde/eval/runner.h"
#include "etde/eval/suite.h"
#include "etde/eval/summary.h"
#include "etde/io/config.h"
#include "etde/process/run_command.h"
#include "etde/sim/scenario.h"
#include "etde/sim/simulator.h"

namespace {

namespace fs = std::filesystem;
using namespace etde::eval;

const fs::path kSource = ETDE_SOURCE_DIR;

TEST(EvalSmoke, RecordsFollowTheSimulatorsStationsAndTruth) {
  const Suite suite = LoadSuite(kSource / "config/eval/smoke.yaml");
  ASSERT_EQ(suite.cases.size(), 1u);
  const EvalCase& c = suite.cases[0];
  const etde::Params params = etde::io::LoadParams(kSource / "config/etde.yaml");
  const RunRecord run = RunCase(c, 1, params, RunOptions{});

  const etde::sim::Scenario scenario = etde::sim::LoadScenario(c.scenario, c.scenario_set);
  const etde::sim::Simulator sim(scenario, params.camera, 1);
  const double rate = params.camera.rate_hz;
  ASSERT_EQ(run.frames.size(), sim.FrameCount(rate, *c.from_m, *c.to_m));
  for (std::size_t k = 0; k < run.frames.size(); ++k) {
    const FrameRecord& f = run.frames[k];
    SCOPED_TRACE("frame " + std::to_string(k));
    EXPECT_EQ(f.frame, k);
    EXPECT_NEAR(f.station_m, sim.StationOfFrame(k, rate, *c.from_m), 1e-12);
    EXPECT_TRUE(f.in_straight);
    ASSERT_TRUE(f.next.has_value());
    EXPECT_EQ(f.next->kind, FeatureKind::kElbow);
    // S_E at station 6.0 m; Δx is along the SCS axis, within the trajectory's small wobble.
    EXPECT_NEAR(f.next->distance_m, 6.0 - f.station_m, 0.02);
    EXPECT_NEAR(f.next->radius_m, 0.762, 1e-9);
    EXPECT_GE(f.times.pose_ms, 0.0);
    EXPECT_GE(f.times.total_ms, 0.0);
    if (f.pipe_type == etde::PipeType::kStraight) {
      EXPECT_FALSE(f.estimate.theta || f.estimate.radius || f.estimate.distance ||
                   f.estimate.length);
    }
  }
  MetricOptions options;
  const SuiteResult result = Summarize(suite, {run}, options);
  EXPECT_EQ(result.all.elbow.detection.features, 1);
  EXPECT_EQ(result.all.elbow.detection.covered, 1);  // the window spans 2.1 m .. 1.0 m
  EXPECT_EQ(result.all.straight.frames, 0);
  EXPECT_EQ(result.times.total.count, run.frames.size());
}

using Result = etde::process::CommandResult;

Result RunEval(const std::string& args) {
  return etde::process::RunCommand(std::string(ETDE_EVAL_EXE) + " " + args + " 2>/dev/null");
}

TEST(EvalCli, JsonPlotsAndExitCodes) {
  const fs::path plots =
      fs::temp_directory_path() / ("etde_eval_plots_" + std::to_string(getpid()));
  fs::remove_all(plots);
  const Result r = RunEval("smoke --json --frames-limit 4 --jobs 2 --plot-dir " + plots.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  nlohmann::json j;
  ASSERT_NO_THROW(j = nlohmann::json::parse(r.out)) << r.out;
  EXPECT_EQ(j["suite"], "smoke");
  ASSERT_EQ(j["cases"].size(), 1u);
  EXPECT_EQ(j["cases"][0]["frames"], 4);
  EXPECT_EQ(j["cases"][0]["elbow"]["covered"], 0);  // four frames do not span the window
  EXPECT_EQ(j["stage_time_ms"]["pipeline"]["count"], 4);
  EXPECT_TRUE(fs::exists(plots / "smoke_pipe_type.svg"));
  EXPECT_TRUE(fs::exists(plots / "smoke_elbow_s1_estimates.svg"));
  fs::remove_all(plots);

  const Result table = RunEval("smoke --frames-limit 2");
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("Suite smoke"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("Stage time"), std::string::npos) << table.out;

  EXPECT_EQ(RunEval("no_such_suite").exit_code, 2);
  EXPECT_EQ(RunEval("smoke --jobs 0").exit_code, 2);
  EXPECT_EQ(RunEval("smoke --only nothing_matches").exit_code, 2);
  EXPECT_EQ(RunEval("smoke --set pose.no_such_key=1").exit_code, 2);
  EXPECT_EQ(RunEval("--help").exit_code, 0);
}

}  // namespace
