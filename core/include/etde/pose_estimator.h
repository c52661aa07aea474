// Camera pose and straight-pipe estimation (§4.1): linear-time band sampling, then a
// Levenberg–Marquardt fit of β to an elliptic cylinder (along-ray residual, RU-EPD), with the
// SCS roll from the gravity vector (SPPE). Warm-starts from the previous trusted frame.
#pragma once

#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"

namespace etde {

class PipePoseEstimator {
 public:
  explicit PipePoseEstimator(const Params& params);
  ~PipePoseEstimator();
  PipePoseEstimator(const PipePoseEstimator&) = delete;
  PipePoseEstimator& operator=(const PipePoseEstimator&) = delete;

  // Allocation-free in steady state. The result stays valid until the next call.
  const PoseResult& Estimate(const Frame& frame);
  // Forget the warm start (e.g. after a gap in the stream).
  void Reset();

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace etde
