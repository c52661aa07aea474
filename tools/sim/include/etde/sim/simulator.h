// The ToF pipeline simulator's library API (issue "ToF pipeline simulator"): renders organized
// camera-frame frames along a scenario's pipeline, with per-frame ground truth in the
// definitions of docs/conventions.md. Deterministic for a given seed: frame k's noise depends only
// on (seed, k), so any frame can be rendered alone, in any order, in any process.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"

namespace etde::sim {

struct Scenario;         // defined in etde/sim/scenario.h
class PipelineGeometry;  // etde/sim/pipeline_geometry.h

enum class FeatureKind : std::uint8_t { kElbow = 0, kTee = 1 };

// One elbow or tee, in the SCS of the straight pipe the camera is in (docs/conventions.md).
struct FeatureTruth {
  FeatureKind kind = FeatureKind::kElbow;
  int segment_index = 0;       // index of the feature in the scenario's segment list
  double distance_m = 0;       // Δx_E (to S_E) or Δx_T (to O_T) along X_S; negative once passed
  double theta = 0;            // θ_E or θ_T, radians, atan2(z_S, y_S)
  double radius_m = 0;         // R_E (bend radius) or r_B (branch radius)
  double length_m = 0;         // l_E (arc length) or l_T = 2 r_B
  double start_station_m = 0;  // station (arc length along the centreline) of S_E or O_T
};

struct FrameTruth {
  std::uint64_t frame_index = 0;
  double time_s = 0;
  double station_m = 0;     // true travelled distance along the centreline (odometer w/o error)
  double odometer_m = 0;    // what the odometer reports (slip, noise)
  PipePose pose;            // true β of the camera in the current straight's SCS
  bool in_straight = true;  // false while the camera is inside an elbow or tee
  int segment_index = 0;    // segment the camera is in
  // Features ahead (and the one the camera is in, with negative distance), nearest first.
  std::vector<FeatureTruth> features;
};

class Simulator {
 public:
  // Throws std::invalid_argument when the scenario and camera are inconsistent.
  Simulator(const Scenario& scenario, const CameraParams& camera, std::uint64_t seed);
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;

  // Stations (centreline arc length) the camera can be placed at: [0, run_length_m()].
  double run_length_m() const;
  // Frames of a whole run at `rate_hz` with the scenario's speed profile (from..to stations).
  std::uint64_t FrameCount(double rate_hz, double from_m, double to_m) const;
  // Station of frame k of such a run.
  double StationOfFrame(std::uint64_t k, double rate_hz, double from_m) const;

  // Renders frame `frame_index` with the camera at `station_m`. `out` is resized only when its
  // size differs (reuse it to avoid allocation). `truth` gets the ground truth of that frame.
  // Render keeps per-frame scratch buffers inside the Simulator: use one Simulator per thread.
  void Render(double station_m, std::uint64_t frame_index, Frame& out, FrameTruth& truth) const;

  // The ground truth alone (no rendering), identical to what Render gives.
  void Truth(double station_m, std::uint64_t frame_index, FrameTruth& truth) const;

  // The camera's true pose in the world frame (X_W along the first straight, Z_W toward
  // gravity): lens position and camera-to-world rotation (camera X fwd, Y right, Z down).
  struct WorldPose {
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  };
  WorldPose CameraPoseAt(double station_m) const;

  const Scenario& scenario() const;
  const PipelineGeometry& geometry() const;
  const CameraParams& camera() const;
  // Unit ray of pixel (row, col) in the camera frame (pinhole model from hfov and vfov).
  Eigen::Vector3d PixelRay(std::uint32_t row, std::uint32_t col) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace etde::sim
