// etde-eval: runs evaluation suites (config/eval/*.yaml) through the simulator and the RT-ETDE
// pipeline in memory and scores the reports against the simulator's ground truth: detection
// and classification per feature, false detections per km of straight pipe, first-detection
// distance, parameter errors and per-stage time (config/eval/README.md defines each figure).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>

#include "etde/eval/metrics.h"
#include "etde/eval/plots.h"
#include "etde/eval/runner.h"
#include "etde/eval/suite.h"
#include "etde/eval/summary.h"
#include "etde/eval/tracked.h"
#include "etde/io/cli.h"
#include "etde/io/config.h"
#include "etde/io/errors.h"

namespace {

constexpr const char* kProgram = "etde-eval";

int Run(int argc, char** argv) {
  CLI::App app{
      "Runs an evaluation suite through the simulator and the RT-ETDE pipeline (in memory) and "
      "prints a table of detection, false detections per km, first-detection distance, "
      "parameter errors and stage times against ground truth. SUITE is a suite file or a name "
      "in config/eval/ (e.g. 'default', 'paper', 'straight_km'); see config/eval/README.md.",
      kProgram};
  std::string suite_arg;
  bool json = false;
  std::string plot_dir;
  int jobs = 1;
  std::uint64_t frames_limit = 0;
  std::string only;
  bool progress_flag = false;
  bool list = false;
  double tracked_at_m = 1.0;
  std::string frames_csv;
  app.add_option("SUITE", suite_arg, "Suite file, or a suite name in config/eval/")->required();
  auto config = etde::io::AddConfigOptions(app);
  app.add_flag("--json", json, "Print the results as JSON on stdout instead of the table");
  app.add_option("--plot-dir", plot_dir,
                 "Write SVG plots (pipe type against odometer per suite group, like Fig. 20; "
                 "estimates against truth per run) into this folder");
  app.add_option("--jobs,-j", jobs, "Runs in parallel (threads; this machine has 2 cores)")
      ->check(CLI::Range(1, 64));
  app.add_option("--frames-limit", frames_limit,
                 "At most this many frames per run (0: no limit); a feature whose window the "
                 "limit cuts short is reported as not covered")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--only", only, "Run only the cases whose name contains this text");
  app.add_flag("--progress", progress_flag, "Show progress on stderr even when not a terminal");
  app.add_flag("--list", list, "List the suite's cases and exit");
  app.add_option("--tracked-at", tracked_at_m,
                 "Distance before S_E / O_T (m) at which tracked and per-frame errors are compared")
      ->check(CLI::Range(0.0, 10.0));
  app.add_option("--frames-csv", frames_csv,
                 "Write every approach frame (truth, per-frame estimate, pose rms, matched track) "
                 "to this CSV file (the input of tools/eval/calibrate_tracker.py)");
  if (const auto code = etde::io::ParseCommandLine(app, argc, argv)) return *code;

  etde::eval::Suite suite = etde::eval::LoadSuite(etde::eval::ResolveSuitePath(suite_arg));
  if (!only.empty()) {
    std::erase_if(suite.cases, [&](const etde::eval::EvalCase& c) {
      return c.name.find(only) == std::string::npos;
    });
    if (suite.cases.empty())
      throw etde::io::ConfigError("--only '" + only + "': no case of suite '" + suite.name +
                                  "' has that in its name (try --list)");
  }
  if (list) {
    for (const etde::eval::EvalCase& c : suite.cases) {
      std::cout << c.name << "  [" << c.group << "]  " << c.scenario.string();
      for (const std::string& s : c.scenario_set) std::cout << " " << s;
      std::cout << "  seeds:";
      for (auto seed : c.seeds) std::cout << " " << seed;
      if (!c.description.empty()) std::cout << "  - " << c.description;
      std::cout << "\n";
    }
    return etde::io::kExitOk;
  }

  const etde::Params params = config->Load();
  // Check every case's overrides before hours of simulation.
  for (const etde::eval::EvalCase& c : suite.cases) (void)etde::eval::CaseParams(c, params);

  etde::eval::MetricOptions metrics;
  metrics.horizon_m = params.bands.etde_far_m + suite.horizon_margin_m;
  metrics.cover_far_m = params.bands.etde_far_m;
  metrics.cover_near_m = params.bands.etde_near_m;
  metrics.persistence_frames = suite.persistence_frames;

  const bool show_progress = progress_flag || isatty(STDERR_FILENO);
  etde::eval::RunOptions options;
  const unsigned cores = std::thread::hardware_concurrency();
  if (cores > 0 && jobs > static_cast<int>(cores)) {
    std::cerr << kProgram << ": --jobs " << jobs << " is more than this machine's " << cores
              << " cores; using " << cores << "\n";
    jobs = static_cast<int>(cores);
  }
  options.jobs = jobs;
  if (frames_limit > 0) options.frames_limit = frames_limit;
  if (show_progress) {
    options.on_progress = [](std::uint64_t done, std::uint64_t total, const std::string& name) {
      std::fprintf(stderr, "\r%s: %s frame %llu/%llu        ", kProgram, name.c_str(),
                   static_cast<unsigned long long>(done), static_cast<unsigned long long>(total));
      std::fflush(stderr);
    };
  }
  options.on_run_done = [show_progress](std::size_t done, std::size_t total,
                                        const etde::eval::RunRecord& run) {
    if (!show_progress) return;
    std::fprintf(stderr, "\r%s: run %zu/%zu done (%s seed %llu, %zu frames)        \n", kProgram,
                 done, total, run.case_name.c_str(), static_cast<unsigned long long>(run.seed),
                 run.frames.size());
  };

  const std::vector<etde::eval::RunRecord> runs = etde::eval::RunSuite(suite, params, options);
  const etde::eval::SuiteResult result = etde::eval::Summarize(suite, runs, metrics);
  if (!plot_dir.empty()) {
    const auto files = etde::eval::WritePlots(runs, metrics, plot_dir);
    std::cerr << kProgram << ": wrote " << files.size() << " plots into " << plot_dir << "\n";
  }
  if (!frames_csv.empty()) etde::eval::WriteFramesCsv(runs, metrics, frames_csv);
  const etde::eval::TrackedResult tracked =
      etde::eval::EvaluateTracked(runs, metrics, tracked_at_m);
  if (json) {
    auto j = etde::eval::ToJson(result);
    j["tracked"] = etde::eval::TrackedToJson(tracked);
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << etde::eval::FormatTable(result);
    std::cout << etde::eval::FormatTracked(tracked);
    std::cout << "\nTracked-feature targets (issue 11):\n";
    for (const auto& c : etde::eval::CheckTrackedTargets(tracked))
      std::cout << "  [" << (c.met ? "met" : "NOT met") << "] " << c.what << ": " << c.measured
                << " (target " << c.target << ")\n";
  }
  std::cout.flush();
  return std::cout ? etde::io::kExitOk : etde::io::kExitRuntimeError;
}

}  // namespace

int main(int argc, char** argv) {
  return etde::io::RunReportingErrors(kProgram, [&] { return Run(argc, argv); });
}
