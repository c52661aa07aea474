// SVG plots of evaluation runs (hand-written SVG: plain text, viewable in any browser).
//   <group>_pipe_type.svg        like the paper's Fig. 20: the reported pipe type against the
//                                odometer, one line per run of the group; the stretches where
//                                the camera is truly inside an elbow or tee are shaded.
//   <case>_s<seed>_estimates.svg θ, radius (R_E / r_B), Δx and length (l_E / l_T) against the
//                                odometer: estimates as dots (elbow blue, tee orange), the truth
//                                of the feature ahead as a black line over its window.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "etde/eval/metrics.h"
#include "etde/eval/records.h"

namespace etde::eval {

// The SVG text of the two kinds of plot (exposed for tests).
std::string PipeTypePlotSvg(const std::string& title, const std::vector<const RunRecord*>& runs);
std::string EstimatesPlotSvg(const RunRecord& run, const MetricOptions& options);

// Writes every plot of `runs` into `dir` (created if needed); returns the files written.
// Throws io::IoError when a file cannot be written.
std::vector<std::filesystem::path> WritePlots(const std::vector<RunRecord>& runs,
                                              const MetricOptions& options,
                                              const std::filesystem::path& dir);

}  // namespace etde::eval
