// EDE: elbow detection (§4.2 inner-annulus coverage) and estimation (§4.3): θ_E, R_E, Δx_E, l_E.
#pragma once

#include "etde/annulus_detector.h"
#include "etde/elbow_direction.h"
#include "etde/elbow_length.h"
#include "etde/elbow_tangent.h"
#include "etde/estimates.h"
#include "etde/params.h"
#include "etde/work_items.h"

namespace etde {

class ElbowEstimator {
 public:
  explicit ElbowEstimator(const Params& params);
  // Allocation-free; the result stays valid until the next call.
  const ElbowEstimate& Process(const ElbowWorkItem& item);

 private:
  Params params_;
  AnnulusDetector detector_;
  ElbowDirectionEstimator direction_;
  ElbowTangentEstimator tangent_;
  ElbowLengthEstimator length_;
  ElbowEstimate result_;
};

}  // namespace etde
