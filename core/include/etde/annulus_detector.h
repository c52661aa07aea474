// §4.2 detection by outlier coverage: concentric annuli of width δ_r around the straight pipe's
// elliptic wall in the SCS Y-Z plane. Inner annulus k (1..num_inner) holds the points with
// ρ − r(θ) in [−m − kδ_r, −m − (k−1)δ_r), outer annulus k those with ρ − r(θ) in
// (m + (k−1)δ_r, m + kδ_r], m = wall_margin_m. Points within ±m of the wall are the pipe itself.
// An annulus is occupied when it holds ≥ ceil(min_points_per_annulus / N_p) points (the
// configured count is at full resolution, so a decision does not change with point skipping).
#pragma once

#include <vector>

#include "etde/estimates.h"
#include "etde/params.h"
#include "etde/scs_cloud.h"
#include "etde/wall_model.h"
#include "etde/work_items.h"

namespace etde {

// Which annulus a radial offset ρ − r(θ) falls in: −k for inner annulus k, +k for outer annulus
// k, 0 on the wall (|offset| ≤ margin) or beyond the last annulus.
int AnnulusOf(double radial_offset, const DetectionParams& params);

// Threshold on the points of one annulus at point skipping `point_skip`.
int AnnulusThreshold(const DetectionParams& params, int point_skip);

class AnnulusDetector {
 public:
  AnnulusDetector(const DetectionParams& params, int point_skip);

  // Counts the points of `cloud` per annulus around `wall`. Allocation-free.
  void Count(const ScsCloud& cloud, const EllipticWall& wall);

  int inner_count(int k) const { return inner_[k - 1]; }  // k = 1..num_inner
  int outer_count(int k) const { return outer_[k - 1]; }  // k = 1..num_outer
  int threshold() const { return threshold_; }
  AnnulusCoverage Coverage() const;
  // §4.2: an elbow when enough inner annuli are occupied.
  bool ElbowDetected() const;
  // §4.2: a tee when enough outer annuli are occupied (the caller gives the elbow priority).
  bool TeeDetected() const;

 private:
  DetectionParams params_;
  int threshold_;
  std::vector<int> inner_;
  std::vector<int> outer_;
};

}  // namespace etde
