// Tracked features against per-frame estimates (issue 11): at a fixed distance before each
// feature's start (S_E / O_T), the per-frame error of that frame's estimate beside the error of
// the feature's track (FrameRecord::tracked, confirmed tracks only), the σ calibration (the
// fraction of tracked parameters within 2σ of the truth) and false tracks. Errors in the units
// of ErrorSamples (θ degrees, R and l percent, Δx metres).
//
// The frame of a feature: the first approach frame (metrics.h) of that feature with true
// Δx ≤ at_m. Per-frame error: that frame's estimate when it is classified as the feature's kind
// and the parameter is known. Tracked error: that frame's matched confirmed track, when it knows
// the parameter. Calibration over the same frames, and over every approach frame with a
// confirmed track ("all frames").
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "etde/eval/metrics.h"
#include "etde/eval/records.h"

namespace etde::eval {

struct Calibration {
  int checked = 0;  // tracked parameters known, compared with the truth
  int within = 0;   // of them, |error| ≤ 2σ
  double Fraction() const { return checked ? double(within) / checked : 0.0; }
  void Add(const Calibration& o) {
    checked += o.checked;
    within += o.within;
  }
};

struct TrackedKind {
  int features = 0;    // features with a frame at the distance
  int with_track = 0;  // of them, with a confirmed track on that frame
  ErrorSamples per_frame, tracked;
  ErrorSummary per_frame_theta, per_frame_radius, per_frame_distance, per_frame_length;
  ErrorSummary tracked_theta, tracked_radius, tracked_distance, tracked_length;
  Calibration at_distance, all_frames;
};

struct TrackedResult {
  double at_m = 1.0;
  TrackedKind elbow, tee;
  int confirmed_tracks = 0;
  int false_tracks = 0;
  // False tracks on runs without any feature (straight pipe only, e.g. straight_km).
  int false_tracks_straight_runs = 0;
  Calibration Overall() const {
    Calibration c = elbow.at_distance;
    c.Add(tee.at_distance);
    return c;
  }
};

TrackedResult EvaluateTracked(const std::vector<RunRecord>& runs, const MetricOptions& options,
                              double at_m);

struct TrackedCheck {
  std::string what, measured, target;
  bool met = false;
};
// The tracked-feature targets against `result`.
std::vector<TrackedCheck> CheckTrackedTargets(const TrackedResult& result);

std::string FormatTracked(const TrackedResult& result);

// One CSV row per approach frame: case, seed, frame, the true feature, the per-frame estimate
// (empty when unknown or of another class), the pose rms residual and the matched track.
// Throws io::IoError when the file cannot be written.
void WriteFramesCsv(const std::vector<RunRecord>& runs, const MetricOptions& options,
                    const std::string& path);
nlohmann::ordered_json TrackedToJson(const TrackedResult& result);

}  // namespace etde::eval
