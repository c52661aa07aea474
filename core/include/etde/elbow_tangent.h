// §4.3.2–§4.3.3 elbow radius and distance from the tangent at T_E.
//
// In the elbow plane (x along X_S, u toward the bend) the torus centre is O_E = (x_SE, R_E); the
// extrados (radius R_E + r_E about O_E) leaves the straight wall at u = −r_E and crosses the axis
// u = 0 at T_E, where its tangent makes the angle γ with X_S:
//   cos γ = R_E / (R_E + r_E)              (Eq. cos γ)
//   R_E   = r_E cos γ / (1 − cos γ)        (Eq. R_E)
//   S_E T_E = R_E tan γ,  x_SE = x_T − S_E T_E,  Δx_E = x_SE   (§4.3.3; the camera's projection
//   on the axis is x = 0 in the SCS)
//
// The tangent: inner outliers within δ_dE of the plane are cut into Y-bands along u; their
// centroids trace the extrados curve x(u). A circle fitted to the centroids between
// u = −r_E and u = +tangent_window_m gives T_E (its crossing with u = 0) and the slope there.
// A circle is the local model of the curve (exact for the torus), so unlike a line or a
// parabola it adds no truncation bias to the slope; the fit is used only where the centroids
// span u = 0 — the tangent is never extrapolated: if the extrados does not reach the axis
// inside the band, the radius is unknown.
//
// Points at distance d from the plane lie on the torus section of radius R_E + sqrt(r_E² − d²)
// about O_E (torus equation), so the slab's centroids trace an extrados of effective tube
// radius r_eff = mean sqrt(r_E² − d²) over the selected points; Eq. R_E uses r_eff (with r_E
// the radius is overestimated by r_E / r_eff − 1, 0.7 % at δ_dE = 50 mm, r_E = 242 mm).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "etde/params.h"
#include "etde/scs_cloud.h"
#include "etde/wall_model.h"

namespace etde {

struct ElbowTangent {
  double radius = 0.0;       // R_E
  double start_x = 0.0;      // x_SE: S_E along X_S (= Δx_E)
  double tangent_x = 0.0;    // x_T: T_E along X_S
  double gamma = 0.0;        // tangent angle γ
  double tube_radius = 0.0;  // r_eff used in Eq. R_E
  int centroids = 0;         // Y-band centroids in the fit
};

class ElbowTangentEstimator {
 public:
  explicit ElbowTangentEstimator(const Params& params);
  // `pipe_radius` is r_E. nullopt when the frame cannot support the tangent. Allocation-free.
  std::optional<ElbowTangent> Estimate(const ScsCloud& points, const EllipticWall& wall,
                                       double theta, double pipe_radius);

 private:
  struct Band {
    double sum_x = 0.0, sum_u = 0.0;
    int count = 0;
  };
  ElbowParams elbow_;
  double margin_;
  std::vector<Band> bands_;
  std::vector<Eigen::Vector2d> centroids_;  // (x, u)
};

}  // namespace etde
