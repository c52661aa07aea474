// The whole RT-ETDE framework in one process (Fig. 4): pose → partition → EDE + TDE → report.
// The offline runner, the evaluation and the benchmarks use this; the DDS components run the
// same stages in separate processes and must produce the same reports.
#pragma once

#include "etde/elbow_estimator.h"
#include "etde/estimates.h"
#include "etde/frame.h"
#include "etde/params.h"
#include "etde/partition.h"
#include "etde/pose_estimator.h"
#include "etde/tee_estimator.h"

namespace etde {

class EtdePipeline {
 public:
  explicit EtdePipeline(const Params& params);
  // Allocation-free in steady state; the report stays valid until the next call.
  const FrameReport& Process(const Frame& frame);

 private:
  PipePoseEstimator pose_;
  EtdePartitioner partitioner_;
  ElbowEstimator elbow_;
  TeeEstimator tee_;
  ElbowWorkItem elbow_item_;
  TeeWorkItem tee_item_;
  FrameReport report_;
};

}  // namespace etde
