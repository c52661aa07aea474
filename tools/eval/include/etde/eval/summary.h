// A suite's runs reduced to figures per case and over the whole suite, printed as a table or
// JSON, with the acceptance targets checked when the suite asks for them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "etde/eval/metrics.h"
#include "etde/eval/records.h"
#include "etde/eval/suite.h"

namespace etde::eval {

struct KindResult {
  DetectionSummary detection;
  ErrorSamples samples;
  ErrorSummary theta_deg, radius_pct, distance_m, length_pct;
};

struct CaseResult {
  std::string name;  // "ALL" for the whole suite
  std::string group;
  std::string description;
  int runs = 0;
  std::uint64_t frames = 0;
  int pose_failures = 0;   // over all frames
  int run_end_frames = 0;  // role run end: the simulated pipe ends inside the pose range
  std::vector<PoseFailure> pose_failure_frames;  // every failed fit outside the run ends
  std::vector<FeatureOutcome> outcomes;
  StraightStats straight;
  KindResult elbow, tee;
  // Through the bend (issue 11): inside-frame errors (samples and summaries only), the bends
  // entered, and l_E over every elbow frame that reports it (approach and inside).
  KindResult inside;
  std::vector<BendOutcome> bends;
  ErrorSummary length_all_pct;
  const KindResult& of(FeatureKind kind) const { return kind == FeatureKind::kElbow ? elbow : tee; }
};

struct StageSummary {
  TimeSummary pose, partition, ede, tde, total;
};

struct SuiteResult {
  std::string name;
  std::string description;
  bool check_targets = false;
  MetricOptions options;
  std::vector<CaseResult> cases;  // in suite order
  CaseResult all;                 // every run of the suite together
  StageSummary times;
};

// Scores `runs` (any order; grouped by case name in the order of suite.cases).
SuiteResult Summarize(const Suite& suite, const std::vector<RunRecord>& runs,
                      const MetricOptions& options);

// The acceptance targets (issue 5 "Done when") against the whole suite.
struct TargetCheck {
  std::string what;
  std::string measured;
  std::string target;
  bool met = false;
};
std::vector<TargetCheck> CheckTargets(const SuiteResult& result);

// The human table (fixed-width text, one section per kind of figure).
std::string FormatTable(const SuiteResult& result);
// Everything the table shows, and the per-feature outcomes, as JSON.
nlohmann::ordered_json ToJson(const SuiteResult& result);

}  // namespace etde::eval
