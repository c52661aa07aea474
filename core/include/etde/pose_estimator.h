// Camera pose and straight-pipe estimation (§4.1): linear-time band sampling, then a
// Levenberg–Marquardt fit of β to an elliptic cylinder (along-ray residual, RU-EPD), with the
// SCS roll from the gravity vector (SPPE). Warm-starts from the previous trusted frame: the fit
// from its model, the sampling from its pixels (tested against that model, so the points chosen
// do not depend on this frame's range noise; see band_sampling.h).
#pragma once

#include "etde/frame.h"
#include "etde/params.h"
#include "etde/pipe_pose.h"

namespace etde {

// X_C range [near_m, far_m] whose two end bands the pose fit samples (§4.1).
struct PoseRange {
  double near_m = 0.0;
  double far_m = 0.0;
};

class PipePoseEstimator {
 public:
  explicit PipePoseEstimator(const Params& params);
  ~PipePoseEstimator();
  PipePoseEstimator(const PipePoseEstimator&) = delete;
  PipePoseEstimator& operator=(const PipePoseEstimator&) = delete;

  // Allocation-free in steady state. The result stays valid until the next call.
  // The bands sit at the ends of the configured pose range (BandParams::pose_near_m..pose_far_m).
  const PoseResult& Estimate(const Frame& frame);
  // The same with the bands at the ends of `range` instead (X_C, metres), e.g. a range cut short
  // so that a feature known to start inside the configured range stays out of the fit.
  const PoseResult& Estimate(const Frame& frame, const PoseRange& range);
  // Forget the warm start, model and sampling hints (e.g. after a gap in the stream). The hints
  // also lapse by themselves after an untrusted frame or when the range changes.
  void Reset();

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace etde
