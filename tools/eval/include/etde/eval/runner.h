// Runs suite cases through the simulator and the pipeline, in memory, and keeps one
// FrameRecord per frame (truth + report + stage times).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "etde/eval/records.h"
#include "etde/eval/suite.h"
#include "etde/params.h"

namespace etde::eval {

struct RunOptions {
  std::optional<std::uint64_t> frames_limit;  // at most this many frames per run
  int jobs = 1;                               // runs in parallel (std::thread)
  // Called after each finished run with (runs done, runs total, the run); serialised.
  std::function<void(std::size_t, std::size_t, const RunRecord&)> on_run_done;
  // Called now and then from the running threads with (frames done, run's frames, case name);
  // serialised.
  std::function<void(std::uint64_t, std::uint64_t, const std::string&)> on_progress;
};

// The pipeline parameters of a case: `base` (from --config/--set) with the case's `params`
// overrides applied and checked. Throws io::ConfigError.
Params CaseParams(const EvalCase& eval_case, const Params& base);

// One run: the case's scenario (with its overrides) rendered frame by frame with `seed`, each
// frame processed by an EtdePipeline. The simulator renders with the pipeline's camera
// (params.camera; the scenario's own camera block is not used), at the case's rate_hz (default
// camera.rate_hz), between from_m and to_m (default the whole run). Stage times come from a
// second, stage-by-stage instance of the same stages fed the same frames (EtdePipeline does not
// expose its stages' times); the total is EtdePipeline::Process itself.
// Throws io::ConfigError for a bad scenario or override, std::runtime_error otherwise.
RunRecord RunCase(const EvalCase& eval_case, std::uint64_t seed, const Params& base,
                  const RunOptions& options);

// Frames RunCase will process for `eval_case` (any seed). Throws like RunCase.
std::uint64_t CaseFrameCount(const EvalCase& eval_case, const Params& base,
                             const RunOptions& options);

// Every (case, seed) of `suite`, `options.jobs` at a time, longest runs first; results in
// suite order.
// The first failure stops the remaining runs and is rethrown.
std::vector<RunRecord> RunSuite(const Suite& suite, const Params& base, const RunOptions& options);

}  // namespace etde::eval
