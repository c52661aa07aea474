// §4.3.1 elbow direction from X-band centroids. The ETDE band is cut into X-bands of width δ_xE
// along X_S; each band holding inner outliers (the elbow region) contributes a centre (y_i, z_i)
// of all its points: the tube's cross-section shifts toward the bend.
//
// The centre is, by elbow.direction_feature:
//  - centroid (the paper): the mean of the band's points. Seen from the straight pipe, the wall
//    on the bend side beyond S_E is hidden behind the intrados corner, so the visible ring loses
//    its bend side and its centroid is pulled AWAY from the bend; while the elbow is still far
//    (the first ~0.4 m past S_E in view) this outweighs the inward shift of the extrados and
//    the centroid points the wrong way (≈ θ_E + 180° at S_E 1.5 m ahead).
//  - circle_centre (default): the centre of an algebraic circle fit (circle_fit.h) to the
//    band's points. The visible wall arcs still lie on the shifted cross-section, so its centre
//    moves toward the bend however much of the ring is hidden.
//
// The paper's Eq. for θ_E is the mean of the centre angles weighted by w_i = sqrt(y_i² + z_i²).
// Averaging angles
// arithmetically breaks at the ±180° wrap, so we take the weighted circular mean
//   θ_E = atan2(Σ w_i sin a_i, Σ w_i cos a_i) = atan2(Σ z_i, Σ y_i),   a_i = atan2(z_i, y_i),
// which equals the paper's weighted mean to first order in the spread of the a_i and is exact
// when they agree. (The paper writes arctan(y/z); our convention is θ = atan2(z, y).)
//
// Refinement (elbow_direction.cc): the centres are measured in the pose fit's SCS, whose axis
// error adds one common offset to all of them; θ_E is therefore taken as the direction of the
// line of centres (their principal axis, oriented by the paper's mean), which that offset does
// not change. One centre alone has no line: the paper's mean stands.
#pragma once

#include <optional>
#include <vector>

#include "etde/circle_fit.h"
#include "etde/params.h"
#include "etde/scs_cloud.h"
#include "etde/wall_model.h"

namespace etde {

class ElbowDirectionEstimator {
 public:
  explicit ElbowDirectionEstimator(const Params& params);
  // θ_E in (−π, π], or nullopt when no band supports it. Allocation-free.
  std::optional<double> Estimate(const ScsCloud& points, const EllipticWall& wall);
  int bands_used() const { return bands_used_; }

 private:
  struct Band {
    KasaCircleSums points;      // the band's (y, z), about its first point: centroid and circle
    int inner = 0;              // inner outliers in the band
    double cy = 0.0, cz = 0.0;  // the band's centre (feature), valid when has_centre
    bool has_centre = false;
  };

  double x_near_, band_width_, margin_;
  int min_points_;
  DirectionFeature feature_;
  std::vector<Band> bands_;
  int bands_used_ = 0;
};

}  // namespace etde
