// §4.3.4 elbow length from the start of the following straight pipe.
//
// Points within δ_dE of the elbow plane, on the extrados half of the tube (farther than R_E
// from O_E), are cut into bands along the arc about O_E (angle φ from S_E, band width δ_xE
// measured along the extrados, i.e. δ_xE / (R_E + r_E) in angle) and reduced to centroids M_i.
// The paper bands along X_C; on a 90° elbow the following straight's extrados is perpendicular
// to X, so a single X-band would hold all of it and its centroid would not be a point of the
// wall: bands along the arc keep each centroid on the surface it samples (for an elbow still
// inside the view, the two agree near S_E where the arc runs along X).
// M_i deviates from the torus when
//   |O_E M_i| − (R_E + r_E) ≥ ΔR_E                                  (§4.3.4 condition)
// and the first deviating M_i, projected on the central arc (angle φ_i), gives
//   l_E = R_E φ_i − R_E arccos((R_E + r_E) / (R_E + r_E + ΔR_E))    (Eq. l_E)
// The compensation is exact for the following straight: its extrados is the line tangent to the
// extrados circle at φ = Φ, whose points at distance R_E + r_E + ΔR_E lie at φ = Φ + arccos(..).
// φ_i is interpolated linearly in the deviation between M_i and the previous (non-deviating)
// centroid, which removes the band quantisation. r_E is the slab's effective tube radius (see
// elbow_tangent.h). No deviating centroid in view, or none before it on the torus: unknown.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "etde/elbow_tangent.h"
#include "etde/params.h"
#include "etde/scs_cloud.h"

namespace etde {

class ElbowLengthEstimator {
 public:
  explicit ElbowLengthEstimator(const Params& params);
  // l_E, or nullopt when the following straight is not seen. Allocation-free.
  std::optional<double> Estimate(const ScsCloud& points, double theta, const ElbowTangent& tangent);
  // The same test on points already within δ_dE of the elbow plane, in its coordinates (x along
  // X_S, u toward the bend; the bend navigator's slab, which it cuts itself). Allocation-free.
  struct InPlanePoint {
    double x = 0.0, u = 0.0;
  };
  std::optional<double> EstimateInPlane(std::span<const InPlanePoint> points,
                                        const ElbowTangent& tangent);

 private:
  struct Band {
    double sum_x = 0.0, sum_u = 0.0;
    int count = 0;
  };
  struct Edge {
    double cos = 1.0, sin = 0.0;  // the direction of band edge k (angle k·width)
  };
  // One test: Begin (the bands for `tangent`; false when it is degenerate), Add every in-plane
  // point within δ_dE, Finish (the first deviating centroid, Eq. l_E).
  bool Begin(const ElbowTangent& tangent);
  void Add(double x, double u);
  std::optional<double> Finish() const;
  // The band of the extrados point at (ax, au) from O_E (−1: φ ≤ 0, before S_E).
  int BandOf(double ax, double au) const;
  static constexpr int kMaxBands = 720;
  ElbowParams elbow_;
  std::vector<Band> bands_;
  std::vector<Edge> edges_;
  ElbowTangent tangent_;  // of the test under way
  double outer_ = 0.0, width_ = 0.0;
  int n_ = 0;
};

}  // namespace etde
