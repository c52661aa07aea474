// Per-frame outputs of EDE and TDE, and the fused report (docs/conventions.md "Offline results").
// A parameter a frame cannot support is std::nullopt, never a made-up number.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "etde/bend_state.h"
#include "etde/pipe_pose.h"

namespace etde {

// §4.2 annulus coverage, kept for diagnostics and health.
struct AnnulusCoverage {
  int inner_occupied = 0;
  int outer_occupied = 0;
};

struct ElbowEstimate {
  std::uint64_t frame_index = 0;
  bool detected = false;
  AnnulusCoverage coverage;
  std::optional<double> theta;     // θ_E, radians, atan2(z_S, y_S)
  std::optional<double> radius;    // R_E, metres (bend radius)
  std::optional<double> distance;  // Δx_E, metres, camera projection → S_E along X_S
  std::optional<double> length;    // l_E, metres (arc length)
};

struct TeeEstimate {
  std::uint64_t frame_index = 0;
  bool detected = false;
  AnnulusCoverage coverage;
  std::optional<double> theta;     // θ_T, radians
  std::optional<double> radius;    // r_B, metres (branch radius)
  std::optional<double> distance;  // Δx_T, metres, camera projection → O_T along X_S
  std::optional<double> length;    // l_T = 2 r_B, metres
};

enum class PipeType : std::uint8_t { kStraight = 0, kElbow = 1, kTee = 2 };
std::string_view ToString(PipeType type);  // "straight" | "elbow" | "tee"

struct FrameReport {
  std::uint64_t frame_index = 0;
  std::int64_t stamp_ns = 0;
  double odometer_m = 0.0;
  PipeType pipe_type = PipeType::kStraight;
  PoseResult pose;
  // The pose is not this frame's fit but the last trusted one, held while an elbow ahead leaves
  // too little straight pipe for the fit (PoseRangePolicy). Not part of the offline JSON.
  bool pose_held = false;
  std::optional<ElbowEstimate> elbow;  // set when the elbow path's result for this frame exists
  std::optional<TeeEstimate> tee;      // set when the tee path's result for this frame exists
  bool degraded = false;               // a path's result is missing (e.g. EDE not running)
  // Where the camera is relative to the elbow (BendNavigator); inside the bend `elbow` holds the
  // navigator's values (ApplyBend) and `pose` the carried one (pose_held).
  BendReport bend;
};

// §4.2: an elbow when the elbow path detects one, else a tee when the tee path does.
PipeType Classify(const ElbowEstimate* elbow, const TeeEstimate* tee);

}  // namespace etde
