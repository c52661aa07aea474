// What etde-eval keeps of each simulated frame: the ground truth that matters for scoring and
// the pipeline's report, reduced to plain values. Metrics, tables and plots work on these
// records only, so they can be tested on hand-made sequences without the simulator.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "etde/estimates.h"

namespace etde::eval {

enum class FeatureKind : std::uint8_t { kElbow = 0, kTee = 1 };
const char* ToString(FeatureKind kind);  // "elbow" | "tee"
PipeType PipeTypeOf(FeatureKind kind);

// Ground truth of one feature as seen from one frame (docs/conventions.md definitions).
struct TruthFeature {
  FeatureKind kind = FeatureKind::kElbow;
  int id = 0;                  // identifies the feature within its run (the scenario segment index)
  double distance_m = 0;       // Δx_E to S_E or Δx_T to O_T, along X_S
  double theta = 0;            // θ_E or θ_T, radians
  double radius_m = 0;         // R_E or r_B
  double length_m = 0;         // l_E or l_T
  double start_station_m = 0;  // station of S_E or O_T (an elbow ends at start + l_E)
};

// The estimate of the class the report gives (elbow estimate for an elbow frame, tee estimate
// for a tee frame; all unknown for a straight frame).
struct EstimateRecord {
  std::optional<double> theta;  // radians
  std::optional<double> radius;
  std::optional<double> distance;
  std::optional<double> length;
};

// Wall-clock time of each stage of one frame, milliseconds. A stage that did not run (the
// partition and EDE/TDE after a failed pose fit) has a negative time.
struct StageTimes {
  double pose_ms = -1;
  double partition_ms = -1;
  double ede_ms = -1;
  double tde_ms = -1;
  double total_ms = -1;  // EtdePipeline::Process as a whole
};

// The track matched to the frame's nearest feature ahead (`next`): the open track of its kind
// whose Δx is nearest the true Δx (within kTrackMatchM), or the only one of its kind when its Δx
// is unknown. Values in the units of EstimateRecord, each with its σ.
struct TrackedRecord {
  std::uint32_t id = 0;
  bool confirmed = false;
  std::optional<double> theta, theta_sigma;
  std::optional<double> radius, radius_sigma;
  std::optional<double> distance, distance_sigma;
  std::optional<double> length, length_sigma;
};
inline constexpr double kTrackMatchM = 0.5;

struct FrameRecord {
  std::uint64_t frame = 0;
  double station_m = 0;     // true position along the centreline
  double odometer_m = 0;    // what the odometer said (the x axis of the paper's Fig. 20)
  bool in_straight = true;  // false while the camera is inside an elbow or tee
  // The simulated pipeline ends inside the pose range (station + pose_far_m + δ_B/2 beyond the
  // run's end): no straight pipe fills the far band, so the fit has nothing to fit there.
  bool pipe_ends_in_pose_range = false;
  std::optional<TruthFeature> next;  // the nearest feature ahead (distance_m > 0), if any
  // The elbow the camera is inside (in_straight false; distance_m = −arc travelled into it).
  std::optional<TruthFeature> inside;
  PipeType pipe_type = PipeType::kStraight;
  bool pose_ok = false;
  bool pose_held = false;  // the report's pose is a held or carried one, not this frame's fit
  BendState bend_state = BendState::kNone;  // the report's bend state (BendNavigator)
  EstimateRecord estimate;
  double pose_rms_m = 0;                 // the pose fit's rms residual (when pose_ok)
  double pose_radius_m = 0;              // its mean wall radius (D_max + D_min) / 4
  std::optional<TrackedRecord> tracked;  // the track of `next`, if any
  StageTimes times;
};

// One simulated run: one case of a suite with one seed.
struct RunRecord {
  std::string case_name;
  std::string group;  // the suite file the case came from (plots are drawn per group)
  std::uint64_t seed = 0;
  std::vector<FrameRecord> frames;
  // Tracks confirmed during the run, and those of them that never matched a true feature of
  // their kind (|Δx_track − Δx_true| < kTrackMatchM on a frame, passed features included).
  int confirmed_tracks = 0;
  int false_tracks = 0;
};

}  // namespace etde::eval
