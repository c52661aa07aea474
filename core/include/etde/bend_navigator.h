// Through the elbow: the camera pose carried along the estimated torus by odometry, and the
// §4.3.4 elbow length measured from inside the bend.
//
// Before S_E the framework looks ahead from straight pipe (§4.1–§4.3) and its fused reports give
// the elbow's θ_E, R_E and Δx_E. The navigator averages them over the approach (S_E as the mean
// of odometer + Δx_E, θ_E as the circular mean, R_E as the mean) and, once the odometer passes
// S_E, carries the camera along the estimated torus:
//   arc s = (odometer − S_E) · R_E / (R_E − r cos(ω − θ_E))   (the wheel's path, BendParams),
//   φ = s / R_E (the turn so far),
//   camera axis along the centreline tangent at s, with the attitude and lens offset of the last
//   trusted straight-pipe pose relative to the local (parallel-transported) centreline frame —
//   the PIG keeps its attitude in the pipe, and a bend turns the frame about the bend's binormal.
// Every frame inside, the points under that carried pose are expressed in the entry straight's
// SCS with S_E at x = 0 (the elbow frame: x along X_S, u toward the bend, d off the elbow plane):
//   p_local = R(β) p_C + (0, dy, dz)      (β: the carried pose; origin on the centreline at s)
//   x = R_E sin φ + x' cos φ − u' sin φ,  u = R_E (1 − cos φ) + x' sin φ + u' cos φ,  d = d'
// and the §4.3.4 deviation test (ElbowLengthEstimator, the same code as from the straight pipe:
// extrados slab within δ_dE of the plane, arc bands of δ_xE, first centroid deviating by ΔR_E
// from the torus, the ΔR_E compensation of Eq. l_E) runs on them. From inside the bend the
// following straight's extrados is in plain view at ~1 m (from the straight pipe it lies beyond
// the ETDE band for a 90° bend), so l_E is measured in the first frames past S_E. l_E is the mean
// of the inside measurements (each gated: the end lies ahead of the camera and within a half
// turn), or — before the first one — the mean of the lengths measured from the straight.
//
// State (BendReport): approaching (S_E ahead), inside (S_E passed; arc travelled and, with l_E
// known, remaining), leaving (the arc within δ_xE of l_E — or of half a turn, π R_E, when l_E
// stayed unknown — until the caller's straight-pipe fit is trusted again: Reacquired()), then
// none. Leaving one band early: l_E errs by a few per cent, and a report inside past the true
// end would classify the following straight as elbow.
// An approach needs min_start_frames fused elbow reports with Δx_E measured (one false detection
// does not start a bend); evidence older than bands.etde_far_m + a band of odometer with no S_E
// reached is forgotten.
//
// Causality as PoseRangePolicy: Observe every fused report in frame order (reports of frames the
// navigator itself called inside are not evidence), then Update with frame k's metadata before
// its pose step, then MeasureInside when Update says inside. Deterministic; every buffer is
// allocated at construction (no heap allocation per frame). Gravity is not used: the carried
// roll comes from the last straight-pipe fit (whose roll gravity fixed).
#pragma once

#include <vector>

#include "etde/bend_state.h"
#include "etde/elbow_length.h"
#include "etde/estimates.h"
#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"

namespace etde {

class BendNavigator {
 public:
  explicit BendNavigator(const Params& params);

  // Fused reports, in frame order (see above).
  void Observe(const FrameReport& report);
  // The state for the frame described by `meta` (once per frame, in frame order).
  const BendReport& Update(const FrameMeta& meta);
  // Inside: the §4.3.4 test on `frame` under the carried pose `carried` (the last trusted
  // straight-pipe pose). Updates the report's length and remaining arc. Allocation-free.
  void MeasureInside(const Frame& frame, const PipePose& carried);
  // Leaving: the caller's straight-pipe fit is trusted again; the bend is closed (state none).
  void Reacquired();
  const BendReport& report() const { return report_; }
  // Forget everything (a gap or restart in the stream).
  void Reset();

  // Fewest fused reports with Δx_E measured before a bend is approached.
  static constexpr int kMinStartFrames = 3;

 private:
  void ForgetEvidence();
  double WheelPathFactor() const;
  void Fill(double odometer_m);

  Params params_;
  ElbowLengthEstimator length_;
  // The slab's points in the elbow plane (x, u; capacity: every skipped point of a frame).
  std::vector<ElbowLengthEstimator::InPlanePoint> slab_;

  // Evidence from the straight pipe (fused reports before S_E).
  int start_n_ = 0;
  double start_sum_ = 0.0;  // Σ (odometer + Δx_E): S_E on the odometer
  int theta_n_ = 0;
  double theta_sin_ = 0.0, theta_cos_ = 0.0;
  int radius_n_ = 0;
  double radius_sum_ = 0.0;
  int outside_length_n_ = 0;
  double outside_length_sum_ = 0.0;
  double last_evidence_odometer_m_ = 0.0;
  bool has_observed_ = false;
  std::uint64_t last_observed_frame_ = 0;

  // The bend being travelled.
  BendState state_ = BendState::kNone;
  double start_odometer_m_ = 0.0;  // S_E, frozen when the camera enters
  double theta_ = 0.0, radius_ = 0.0;
  double factor_ = 1.0;  // centreline arc per odometer metre in the bend (wheel path)
  PipePose last_pose_;   // the last trusted straight-pipe pose observed
  int inside_length_n_ = 0;
  double inside_length_sum_ = 0.0;
  double last_odometer_m_ = 0.0;
  BendReport report_;
};

// The fused report under the navigator's state for its frame: stores `bend` in report.bend and,
// inside the bend, replaces the elbow estimate (whose straight-pipe model the bend's wall
// defeats) with the navigator's θ_E, R_E, l_E and Δx_E = −arc travelled (docs/conventions.md),
// and classifies the frame elbow. Used by EtdePipeline and etde-pose alike.
void ApplyBend(const BendReport& bend, FrameReport& report);

}  // namespace etde
