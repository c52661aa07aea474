// The baseline a user would otherwise assemble for §4.1: PCL's RANSAC cylinder segmentation
// (NormalEstimation + SACSegmentationFromNormals, SACMODEL_CYLINDER) on the pose band of the
// same frames. Benchmark and evaluation only: PCL never enters etde_core, and this header does
// not include PCL (its headers compile slowly).
#pragma once

#include <memory>

#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"

namespace etde::bench {

struct PclCylinderOptions {
  int point_skip = 8;          // N_p: every N_p-th point of the pose band (as the core skips)
  int normal_neighbours = 30;  // k of the normal estimation
  double distance_threshold_m = 0.01;
  double normal_distance_weight = 0.05;
  int max_iterations = 200;
  // The prior a user has: the pipe runs ahead, its axis within this angle of the camera's X.
  double max_axis_angle_deg = 15.0;
};

// β from PCL's circular cylinder (D_max = D_min = 2r, ovality_angle 0), roll from the frame's
// gravity exactly as the core does it. status is kOk, kTooFewPoints (band too sparse),
// kNoConvergence (RANSAC found no model) or kNoGravity.
class PclCylinderBaseline {
 public:
  PclCylinderBaseline(const Params& params, const PclCylinderOptions& options);
  ~PclCylinderBaseline();
  PclCylinderBaseline(const PclCylinderBaseline&) = delete;
  PclCylinderBaseline& operator=(const PclCylinderBaseline&) = delete;

  PoseResult Estimate(const Frame& frame);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace etde::bench
