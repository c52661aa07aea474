// TDE: tee detection (§4.2 outer-annulus coverage) and estimation (§4.4): θ_T, r_B, Δx_T, l_T.
#pragma once

#include "etde/annulus_detector.h"
#include "etde/estimates.h"
#include "etde/params.h"
#include "etde/tee_bands.h"
#include "etde/work_items.h"

namespace etde {

class TeeEstimator {
 public:
  explicit TeeEstimator(const Params& params);
  // Allocation-free; the result stays valid until the next call.
  const TeeEstimate& Process(const TeeWorkItem& item);

 private:
  // §4.4.1: weighted mean direction over C-bands lower..upper (see tee_estimator.cc).
  double RunDirection(const ScsCloud& points, int lower, int upper) const;

  Params params_;
  AnnulusDetector detector_;
  CBands bands_;
  TeeEstimate result_;
};

}  // namespace etde
