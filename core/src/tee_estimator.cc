// TDE (§4.2 outer annuli, §4.4.1–§4.4.3).
//
// §4.4.3: the paper takes E_T as the highest-intensity band's circumcircle point projected on
// X_T, and O_T = E_T − 2 r_B. That point lies on the branch's far wall, x = x_c + r_B cos ψ
// (x_c: branch axis, ψ: its angle on the branch circle, ≈ 0 in the brightest band), but only
// while that wall is inside the ETDE band; once it is cut off at the band's far end the
// brightest points sit at the cut. We take E_T = x_c + r_B from the circumcentre of the same
// three points instead: identical to the paper's E_T for ψ = 0, and still right when the far
// wall is cut off. Hence O_T = E_T − 2 r_B = x_c − r_B, Δx_T = x(O_T), l_T = 2 r_B. With the
// along-ray fit (tee.radius_feature, default) x_c and r_B are the fitted cylinder's.
#include "etde/tee_estimator.h"

#include <algorithm>
#include <cmath>

#include "etde/branch_fit.h"
#include "etde/circumcircle.h"
#include "etde/wall_model.h"

namespace etde {

namespace {

// Projection on the X_T–Z_T plane: (x, w), w = −y sin θ_T + z cos θ_T (across the branch).
Eigen::Vector2d ProjectXZ(const ScsPoint& p, double cos_t, double sin_t) {
  return {p.x, -p.y * sin_t + p.z * cos_t};
}

}  // namespace

double TeeEstimator::RunDirection(const ScsCloud& points, int lower, int upper) const {
  // The paper's θ_T is the direction of the single highest-intensity point of the brightest
  // C-band. The branch wall's intensity is symmetric about the branch plane but very flat near
  // its peak (0.2 % over 5° on a closed-form tee), so which sample is the maximum is decided by
  // the pixel and N_p spacing and by the C-band boundaries: 0.4° off at N_p = 1, ~1° at N_p = 8
  // without any noise, worse with intensity noise. The outer outliers of the run of occupied
  // C-bands around the brightest band (the same run §4.4.2 takes its end points from) are
  // symmetric about the branch plane as a whole; their intensity-weighted mean direction keeps
  // the paper's emphasis on the bright, camera-facing wall without the quantisation.
  const int n = bands_.size();
  const int span = bands_.Wrap(upper - lower) + 1;
  double sum_c = 0.0, sum_s = 0.0;
  for (const ScsPoint& p : points) {
    const double theta = std::atan2(p.z, p.y);
    const int b = bands_.IndexOf(theta);
    if (b < 0 || bands_.Wrap(b - lower) >= span || span > n) continue;
    const double w = std::max(0.0f, p.intensity);
    sum_c += w * std::cos(theta);
    sum_s += w * std::sin(theta);
  }
  return std::atan2(sum_s, sum_c);
}

TeeEstimator::TeeEstimator(const Params& params)
    : params_(params), detector_(params.detection, params.point_skip), bands_(params.tee) {}

const TeeEstimate& TeeEstimator::Process(const TeeWorkItem& item) {
  result_ = TeeEstimate{};
  result_.frame_index = item.header.frame_index;
  if (!item.header.pose_ok) return result_;

  detector_.Count(item.points, EllipticWall(item.header.pipe));  // §4.2 outer annuli
  result_.coverage = detector_.Coverage();
  result_.detected = detector_.TeeDetected();
  if (!result_.detected) return result_;

  // Before the branch's far wall is inside the band, the camera sees only the two flanks of the
  // branch (cut at the band's end), one on each side of θ_T: the brightest C-band then lies on
  // a flank, and θ_T, r_B and Δx_T would be tens of degrees and centimetres off. Report them
  // unknown until the far wall is in view.
  int near_cut = 0;
  const double cut = params_.bands.etde_far_m - params_.tee.cut_margin_m;
  for (const ScsPoint& p : item.points) near_cut += p.x >= cut;
  if (near_cut >= detector_.threshold()) return result_;

  // §4.4.1: brightest C-band by mean intensity, then its highest-intensity point.
  bands_.Fill(item.points);
  const std::optional<int> first = bands_.Brightest();
  if (!first) return result_;
  const ScsPoint& peak = bands_[*first].brightest;
  // §4.4.2: the occupied bands farthest from the brightest one on either side. Without both
  // the branch's opening is not seen as a whole (e.g. one flank only): nothing is estimated.
  std::optional<int> lower, upper;
  bands_.FarthestOccupied(*first, lower, upper);
  if (!lower || !upper || *lower == *upper) return result_;
  const double theta = params_.tee.direction_feature == TeeDirectionFeature::kRunMean
                           ? RunDirection(item.points, *lower, *upper)
                           : std::atan2(peak.z, peak.y);

  // §4.4.2: farthest points of the brightest band and of those two bands, projected on the
  // X_T–Z_T plane; r_B is their circumradius.
  const double c = std::cos(theta), s = std::sin(theta);
  std::optional<Circle2d> circle = Circumcircle(ProjectXZ(bands_[*first].farthest, c, s),
                                                ProjectXZ(bands_[*lower].farthest, c, s),
                                                ProjectXZ(bands_[*upper].farthest, c, s));
  if (!circle) return result_;
  // §4.4.3 (see the note at the top): E_T = x_c + r_B, O_T = E_T − 2 r_B. A far wall beyond the
  // band's end means the brightest band was not on it (the branch is cut off): unknown.
  const double end_x = circle->centre.x() + circle->radius;
  if (end_x > params_.bands.etde_far_m) return result_;
  // r_B refined on the branch wall by the along-ray fit (etde/branch_fit.h); where that fit has
  // too few points or does not converge, the circumcircle stands.
  if (params_.tee.radius_feature == TeeRadiusFeature::kAlongRayFit) {
    if (const auto fit = FitBranchAlongRay(item.points, bands_, *lower, *upper, theta, *circle, {}))
      circle = fit;
  }
  result_.theta = theta;
  result_.radius = circle->radius;
  result_.distance = circle->centre.x() - circle->radius;
  result_.length = 2.0 * circle->radius;
  return result_;
}

}  // namespace etde
