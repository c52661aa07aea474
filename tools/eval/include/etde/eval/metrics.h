// Scoring a run's reports against ground truth. The definitions here are the ones
// config/eval/README.md documents; change both together.
//
// Frame roles (RoleOf), from the truth of each frame:
//   approach  — the camera is in a straight pipe and the nearest feature ahead starts within the
//               detection horizon H: 0 < Δx ≤ H. H = bands.etde_far_m + horizon_margin_m
//               (2.0 + 0.5 = 2.5 m by default): nothing of a feature farther than the ETDE band's
//               far end can be in the band, the margin absorbs pose error and early sightings.
//   straight  — the camera is in a straight pipe and no feature starts within H.
//   inside    — the camera is inside an elbow or a tee (no detection score; inside an elbow the
//               frames are scored through the bend, CollectInsideErrors / EvaluateBends).
//   run end   — straight pipe, but the simulated pipeline ends inside the pose range (its far
//               band, pose_far_m ahead, lies past the end of the run): not straight-pipe frames
//               (the pose fit has no far band to fit; these were 23 of the 98 "straight-pipe
//               pose failures" of each paper run before issue 11). Not scored.
// A false detection is a straight frame classified elbow or tee.
// A feature's window is its approach frames. It is *covered* when the window reaches at least
// from Δx ≥ etde_far_m down to Δx ≤ etde_near_m (a run cut short by --frames-limit may not).
// It is *detected* when the window holds `persistence_frames` (2) consecutive frames classified
// elbow or tee, and *classified right* when it holds that many consecutive frames of its own
// class. Its first-detection distance is the true Δx at the first frame of the first such run of
// right-class frames. Consecutive means adjacent records of the run (frame k and k+1).
// Estimation errors use every window frame classified with the feature's own class whose
// parameter is known (non-null); frames where it is null are counted as "unknown".
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "etde/eval/records.h"

namespace etde::eval {

struct MetricOptions {
  double horizon_m = 2.5;     // H
  double cover_far_m = 2.0;   // a covered window reaches Δx ≥ this (bands.etde_far_m)
  double cover_near_m = 1.2;  // ... and Δx ≤ this (bands.etde_near_m)
  int persistence_frames = 2;
};

enum class FrameRole { kStraight, kApproach, kInside, kRunEnd };
FrameRole RoleOf(const FrameRecord& record, const MetricOptions& options);

// (est − truth) wrapped into (-180, 180] degrees.
double AngleErrorDeg(double estimate_rad, double truth_rad);

struct FeatureOutcome {
  std::string case_name;
  std::uint64_t seed = 0;
  TruthFeature truth;  // as seen at the first window frame (distance_m of that frame)
  int window_frames = 0;
  bool covered = false;
  bool detected = false;
  bool classified = false;
  std::optional<double> first_detection_m;  // Δx at the first confirmed right-class detection
  int wrong_class_frames = 0;               // window frames classified as the other feature
};

// One outcome per feature that has at least one approach frame, in order of first appearance.
std::vector<FeatureOutcome> EvaluateFeatures(const RunRecord& run, const MetricOptions& options);

// A frame whose pose fit failed (not a run-end frame, whose far band lies past the pipe's end),
// with where it lies: its role, and the true station past the end (S_E + l_E, O_T + l_T) of the
// last feature the camera passed, if any (the re-acquisition after a feature).
struct PoseFailure {
  std::string case_name;
  std::uint64_t seed = 0;
  std::uint64_t frame = 0;
  double station_m = 0;
  FrameRole role = FrameRole::kStraight;
  std::optional<double> past_feature_end_m;
  std::optional<FeatureKind> passed_kind;
};
const char* ToString(FrameRole role);  // "straight" | "approach" | "inside" | "run end"
std::vector<PoseFailure> CollectPoseFailures(const RunRecord& run, const MetricOptions& options);

struct StraightStats {
  int frames = 0;
  double length_m = 0;    // Σ |station_k − station_{k−1}| over adjacent straight frames
  int false_frames = 0;   // straight frames classified elbow or tee
  int false_events = 0;   // maximal runs of adjacent false frames
  int pose_failures = 0;  // straight frames whose pose fit failed
  double FalsePerKm() const { return length_m > 0 ? false_frames / (length_m / 1000.0) : 0.0; }
  void Add(const StraightStats& other);
};
StraightStats EvaluateStraight(const RunRecord& run, const MetricOptions& options);

// Signed errors of the four parameters of one feature kind.
//   theta: degrees (wrapped); radius and length: relative, percent of the truth; distance: metres.
struct ErrorSamples {
  std::vector<double> theta_deg, radius_pct, distance_m, length_pct;
  int frames = 0;  // window frames of the right class (the denominators of the known fractions)
  int theta_unknown = 0, radius_unknown = 0, distance_unknown = 0, length_unknown = 0;
  void Add(const ErrorSamples& other);
};
struct RunErrors {
  ErrorSamples elbow, tee;
  ErrorSamples& of(FeatureKind kind) { return kind == FeatureKind::kElbow ? elbow : tee; }
  const ErrorSamples& of(FeatureKind kind) const {
    return kind == FeatureKind::kElbow ? elbow : tee;
  }
  void Add(const RunErrors& other) {
    elbow.Add(other.elbow);
    tee.Add(other.tee);
  }
};
RunErrors CollectErrors(const RunRecord& run, const MetricOptions& options);

// Through the bend (issue 11). Inside frames: the camera inside an elbow (truth), scored against
// that elbow with Δx_E = −arc travelled (docs/conventions.md): every inside frame counts in
// `frames`; a frame not classified elbow has all four parameters unknown.
ErrorSamples CollectInsideErrors(const RunRecord& run);

// One elbow the camera enters, from its first inside frame on.
//   length_known_at_exit: l_E is reported at the last frame inside the elbow that is classified
//     elbow (the report's last frame in the bend: the navigator leaves δ_xE before its estimated
//     end), i.e. known before the camera leaves it; length_at_exit_pct its error there.
//   first_length_arc_m: the true arc travelled at the first inside frame reporting l_E.
//   reacquire_m: true station past the elbow end E_E (= S_E + l_E) of the first frame in the
//     following straight whose pose is this frame's trusted fit (not held or carried) and whose
//     report is no longer inside the bend; nullopt when none (reached_end: the run has frames
//     past E_E at all).
struct BendOutcome {
  std::string case_name;
  std::uint64_t seed = 0;
  TruthFeature truth;  // as seen at the first inside frame
  int inside_frames = 0;
  bool length_known_at_exit = false;
  std::optional<double> length_at_exit_pct;
  std::optional<double> first_length_arc_m;
  bool reached_end = false;
  std::optional<double> reacquire_m;
};
std::vector<BendOutcome> EvaluateBends(const RunRecord& run);

// The q-quantile (0 ≤ q ≤ 1) by linear interpolation between the closest ranks of the sorted
// values (numpy's default): x[(n−1)q]. nullopt when empty.
std::optional<double> Quantile(std::span<const double> values, double q);

struct ErrorSummary {
  std::size_t count = 0;
  double median_abs = 0;  // median of |e|
  double p95_abs = 0;     // 95th percentile of |e|
  double bias = 0;        // mean of e (signed)
  double max_abs = 0;
};
ErrorSummary Summarize(std::span<const double> errors);

// Median / 95th percentile / max of non-negative samples (stage times); count 0 when empty.
struct TimeSummary {
  std::size_t count = 0;
  double median = 0, p95 = 0, max = 0;
};
TimeSummary SummarizeTimes(std::span<const double> samples);

// Detection figures of one feature kind over a set of outcomes.
struct DetectionSummary {
  int features = 0;  // with at least one window frame
  int covered = 0;
  int detected = 0;                                              // among covered
  int classified = 0;                                            // among covered
  std::optional<double> first_min_m, first_mean_m, first_max_m;  // over classified features
  int wrong_class_frames = 0;
  int window_frames = 0;
  double DetectionRate() const { return covered ? double(detected) / covered : 0.0; }
  double ClassificationRate() const { return covered ? double(classified) / covered : 0.0; }
};
DetectionSummary SummarizeDetection(std::span<const FeatureOutcome> outcomes, FeatureKind kind);

}  // namespace etde::eval
