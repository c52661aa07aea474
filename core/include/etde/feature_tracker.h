// Tracked features: every detected elbow and tee becomes a track whose parameters (θ, R_E or
// r_B, Δx, l) are fused over frames, each with a standard deviation, so the controller gets one
// estimate per feature that improves as the camera approaches instead of a new, noisy one per
// frame. The per-frame estimates (FrameReport) are not changed by this.
//
// Per frame, FeatureTracker::Update(report) (call it for every fused report, in frame order):
//   1. Prediction. A track keeps its start (S_E or O_T) as a position on the odometer,
//      s = odometer + Δx, so its Δx on this frame is s − odometer(k): propagated by odometry on
//      every frame, with or without a detection. Odometry adds variance
//      tracker.odometry_sigma_per_m² × |distance travelled| to s (a random walk).
//   2. Association. The frame's detection (the report's class: an elbow frame's elbow estimate,
//      a tee frame's tee estimate) goes to the open track of its kind that it fits best: the
//      Mahalanobis distance of its Δx to the track's prediction below the χ² gate (1 degree of
//      freedom) of tracker.gate_sigma; when either lacks Δx, the nearest in θ, ungated. A
//      detection while
//      a track of its kind predicts the camera at or inside that feature (Δx < tracker.
//      min_update_distance_m, and before its end) belongs to that track and is not fused: from
//      there the per-frame estimates look at a bend from inside and are not supported (issue 11).
//      A detection gated out of every track but whose Δx puts the feature within a track's own
//      extent (l, as in the closing rule) goes to that track: two features of a kind cannot
//      overlap, so it is that feature with an outlying Δx (rejected by the fusion gate below).
//      A detection no track takes opens a new, tentative track.
//   3. Fusion, per parameter. Each known parameter z with its per-frame standard deviation σ(z)
//      (below) passes a χ² gate (1 degree of freedom, tracker.gate_sigma) against the track's
//      value, then the value is the inverse-variance weighted mean: P ← (1/P + 1/σ²)⁻¹,
//      x ← x + P/σ² (z − x) (a Kalman filter of a constant; θ wrapped). A parameter gated out
//      tracker.max_rejections times in a row, and more often than it was fused, is re-initialised
//      from the newest measurement (the track had started from an outlier). The reported σ is
//      √(P + σ_floor²): σ_floor is the error that fusing does not average out (a bias of the
//      per-frame estimator at that feature, shared by every frame), measured on the training
//      suite.
//   4. Life cycle. Tentative until tracker.confirm_detections detections; a tentative track not
//      detected for tracker.tentative_timeout_m of odometer is dropped (never reported). A track
//      is closed when passed: Δx < −(l + tracker.close_margin_m), l the tracked length, else
//      R·π/2 for an elbow of known radius (a 90° bend), else 0; a confirmed track with Δx
//      unknown is closed after tracker.lost_after_m of odometer without a detection. A closed
//      track is reported (status closed) on the frame it closes, then its slot is freed.
//
// Per-frame σ from the evidence: σ = (a + b·d + c·(1 m)/(e + 0.05 m)) · g for each parameter
// and kind (relative to the value for R and l: σ_R = R·(...)), with
//   d  the frame's distance to the feature: its Δx when measured, else the track's prediction,
//      else bands.etde_far_m; never below 0 (the error grows with distance);
//   e  how much of the feature the ETDE band shows beyond the point the estimate needs: for an
//      elbow from its tangent point T_E = S_E + √(r² + 2 R_E r) (§4.3.3), for a tee from E_T =
//      O_T + 2 r_B, to bands.etde_far_m; 0 when Δx or the radius is unknown (the estimate then
//      rests on the fewest Y-bands / C-bands: measured, the first frames with R_E known err by
//      up to 10 %);
//   g  = √(1 + (pose rms residual / tracker.pose_rms_ref_m)²): a poorly fitted straight pipe
//      degrades every parameter judged against it.
// Per-frame bias: before a detection is associated or fused, the per-frame estimator's mean error
// at the frame's extent e, β = bias + bias_edge·(1 m)/(e + 0.05 m), is removed (z ← z − β for Δx,
// z ← z·(1 − β) for R and l, whose error is relative to the estimate). The first frames that
// measure R_E see little of the bend past T_E and err low (−2.5 % on average with e < 0.05 m on
// the training suite): fusion averages out only the random part, and this common part would
// otherwise stay in the track. θ has no bias model (about the pipe axis every direction is
// alike); the tees' r_B error is a bias of each tee that a common model does not describe.
// a, b, c, σ_floor and the bias are calibrated by tools/eval/calibrate_tracker.py on the suite
// config/eval/tracker_training.yaml (other geometry and seeds than the evaluation suites);
// params.cc holds the result.
//
// Deterministic; fixed capacity (kMaxTracks), no heap memory at all.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

#include "etde/estimates.h"
#include "etde/params.h"

namespace etde {

enum class TrackKind : std::uint8_t { kElbow = 0, kTee = 1 };
std::string_view ToString(TrackKind kind);  // "elbow" | "tee"

enum class TrackStatus : std::uint8_t {
  kTentative = 0,  // fewer than confirm_detections detections so far
  kConfirmed = 1,
  kClosed = 2,  // passed (reported once, on the frame it closed)
};
std::string_view ToString(TrackStatus status);  // "tentative" | "confirmed" | "closed"

// One fused parameter: its value and standard deviation when known.
struct TrackedValue {
  bool known = false;
  double value = 0.0;
  double sigma = 0.0;
  int fused = 0;     // measurements fused into it
  int rejected = 0;  // measurements gated out (in total)
};

struct FeatureTrack {
  std::uint32_t id = 0;  // 1, 2, ... in order of creation (per tracker, never reused)
  TrackKind kind = TrackKind::kElbow;
  TrackStatus status = TrackStatus::kTentative;
  double first_seen_odometer_m = 0.0;  // odometer of the frame that opened the track
  double last_seen_odometer_m = 0.0;   // odometer of its last associated detection
  int detections = 0;                  // frames associated with it
  TrackedValue theta;                  // θ_E or θ_T, radians, wrapped into (−π, π]
  TrackedValue radius;                 // R_E or r_B, metres
  TrackedValue distance;               // Δx_E to S_E or Δx_T to O_T at this frame, metres
  TrackedValue length;                 // l_E or l_T, metres
};

inline constexpr int kMaxTracks = 8;

// The tracks after one frame: open ones (tentative and confirmed) and those that closed on it,
// in order of id.
struct FeatureTracks {
  std::uint64_t frame_index = 0;
  double odometer_m = 0.0;
  int count = 0;
  std::array<FeatureTrack, kMaxTracks> tracks{};
};

class FeatureTracker {
 public:
  explicit FeatureTracker(const Params& params);
  // Feed every fused report in frame order (degraded ones too: a missing path is no detection).
  // Allocation-free; the result stays valid until the next call.
  const FeatureTracks& Update(const FrameReport& report);
  const FeatureTracks& tracks() const { return out_; }
  // Forget every track (a restart of the stream); ids continue.
  void Reset();

 private:
  // A fused scalar: value x, variance P of its random part.
  struct Filter {
    bool known = false;
    double x = 0.0;
    double p = 0.0;
    int fused = 0;
    int rejected = 0;
    int rejected_in_row = 0;
  };
  struct Slot {
    bool used = false;
    FeatureTrack track;
    Filter theta, radius, start, length;  // start: s = odometer + Δx
    double last_odometer_m = 0.0;         // odometer the start's variance was propagated to
  };
  struct Measurement {
    TrackKind kind = TrackKind::kElbow;
    std::optional<double> theta, radius, distance, length;
    double odometer_m = 0.0;
    double quality = 1.0;  // g, the evidence factor
    double extent = 0.0;   // e, the visible extent beyond T_E / E_T, metres
  };

  void Predict(Slot& slot, double odometer_m) const;
  double PredictedDistance(const Slot& slot, double odometer_m) const;
  bool Inside(const Slot& slot, double odometer_m) const;
  double Extent(const Slot& slot) const;
  int Associate(const Measurement& m) const;
  void Fuse(Slot& slot, const Measurement& m);
  void Open(const Measurement& m);
  void Retire(double odometer_m);
  void Publish(std::uint64_t frame_index, double odometer_m);
  // Subtracts the calibrated mean error of `parameter` at the measurement's extent from z.
  void RemoveBias(const Measurement& m, int parameter, std::optional<double>& z) const;
  // Per-frame σ of a parameter of measurement `m` at distance d.
  double SigmaOf(const Measurement& m, int parameter, double d, double value) const;

  TrackerParams p_;
  double etde_far_m_ = 0.0;
  double gate_ = 0.0;  // χ² gate, 1 degree of freedom
  std::array<Slot, kMaxTracks> slots_{};
  std::uint32_t next_id_ = 1;
  FeatureTracks out_;
};

}  // namespace etde
