// §4.1: band sampling → robust elliptic-cylinder fit → roll from gravity (SPPE) → β.
#include "etde/pose_estimator.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include "etde/band_sampling.h"
#include "etde/multipath_bias.h"
#include "etde/pose_fit.h"

namespace etde {

namespace {

// Fewest points per band: a circle needs 3, and the axis needs both bands.
constexpr int kMinPointsPerBand = 3;
// After the first solve the inlier threshold adapts to the fit's own spread: kMadFactor robust
// standard deviations (1.4826·median |r|), at least kMinThreshold, at most outlier_threshold_m.
// With Gaussian noise 4σ keeps 99.99 % of the wall points; being symmetric, the cut adds no bias
// to the along-ray fit.
constexpr double kMadFactor = 4.0;
constexpr double kMinThresholdM = 0.001;
// Gate-and-solve rounds per fit; each later round starts from the previous solution (2–3 LM
// iterations), then a last gate counts the inliers.
constexpr int kSolves = 3;
// Roll continuity from the previous frame's Z when gravity is unusable: any non-degenerate
// previous Z will do (it is perpendicular to the previous axis, so never near the new one).
constexpr double kContinuityMinSin = 0.1;
// Multipath correction: a fit is redone on the corrected ranges at most this often per frame.
constexpr int kMultipathRefits = 3;

double MeanRadius(const EllipticCylinder& model) {
  return 1.0 / std::sqrt(0.5 * (model.conic(0, 0) + model.conic(1, 1)));
}

}  // namespace

struct PipePoseEstimator::Impl {
  explicit Impl(const Params& p)
      : params(p), fitter(CylinderFitter::Create(std::min(p.pose.num_points, kMaxPosePoints))) {
    if (p.pose.residual == PoseResidual::kAlongRay && p.pose.multipath_albedo > 0.0) {
      multipath = std::make_unique<StraightPipeMultipathBias>(p.camera, p.pose.multipath_albedo,
                                                              p.pose.multipath_frequency_1_hz,
                                                              p.pose.multipath_frequency_2_hz);
    }
  }

  PoseStatus RobustFit(EllipticCylinder& model);
  // The multipath correction: the samples' measured points shortened along their rays by the
  // bias predicted for `model` (its radius and its axis); the table is re-made for the model's
  // radius when that moved (FollowRadius).
  void CorrectSamples(const EllipticCylinder& model);
  // Refits on corrected samples until the table's radius is the fit's (first frame, a pipe
  // of another diameter), at most kMultipathRefits times.
  PoseStatus RefitCorrected(EllipticCylinder& model);
  bool Plausible(const EllipticCylinder& model) const;
  const PoseResult& Fail(PoseStatus status) {
    hints.Clear();  // an untrusted frame leaves nothing to warm-start the sampling from
    result.status = status;
    result.pose = PipePose{};
    return result;
  }

  Params params;
  SampleSet samples;
  SamplingHints hints;  // the last trusted frame's sample pixels (warm sampling)
  std::unique_ptr<CylinderFitter> fitter;
  std::unique_ptr<StraightPipeMultipathBias> multipath;    // null: no correction
  std::array<Eigen::Vector3f, kMaxPosePoints> measured{};  // the samples before correction
  bool corrected = false;                                  // the samples hold the corrected points
  std::array<double, kMaxPosePoints> residuals{};
  std::array<double, kMaxPosePoints> scratch{};
  std::array<double, kMaxPosePoints> sigma{};          // relative range noise of each sample
  std::array<bool, kMaxPosePoints> previous_inlier{};  // the last gate's verdicts
  bool has_previous = false;
  EllipticCylinder previous;  // last trusted model, roll-aligned (its rotation is the SCS's)
  PoseResult result;
};

// Gate-and-solve rounds on the same samples: (1) gate the points by their residual under the
// start model (at least pose.outlier_threshold_m) and solve; (2..kSolves) re-gate with the
// adaptive threshold of the current solution and solve again from it; finally count the inliers
// of the final model (earlier when a gate keeps exactly the points the last solve used). A minority
// of wrong points (flying pixels, dropouts' neighbours, a feature's start inside a band) is removed
// by the gates; the symmetric cut does not bias the along-ray fit.
PoseStatus PipePoseEstimator::Impl::RobustFit(EllipticCylinder& model) {
  const PoseParams& pp = params.pose;
  const int n = std::min(samples.count, fitter->capacity());
  const bool weighted = pp.residual == PoseResidual::kAlongRay && pp.weight_by_amplitude;
  fitter->SetPoints(samples);
  result.iterations = 0;
  for (int stage = 0; stage <= kSolves; ++stage) {
    fitter->Residuals(model, pp.residual, residuals.data());
    // Expected range noise of each point under the current model, relative to the median point
    // (1 when unweighted): the normalised residual z = r/σ is what the gates compare.
    for (int i = 0; i < n; ++i) {
      sigma[i] = weighted ? RangeNoiseScale(model, samples.samples[i].point.cast<double>()) : 1.0;
      scratch[i] = sigma[i];
    }
    if (weighted) {
      std::nth_element(scratch.begin(), scratch.begin() + n / 2, scratch.begin() + n);
      const double median_sigma = scratch[n / 2];
      for (int i = 0; i < n; ++i) sigma[i] /= median_sigma;
    }
    for (int i = 0; i < n; ++i) {
      // The first gate is on the plain residual: the start model's noise weights are not
      // trusted yet (a rough start makes grazing far points look noisier than they are).
      const double z = stage == 0 ? residuals[i] : residuals[i] / sigma[i];
      scratch[i] = std::isfinite(z) ? std::abs(z) : 1e9;
    }
    std::nth_element(scratch.begin(), scratch.begin() + n / 2, scratch.begin() + n);
    const double spread = kMadFactor * 1.4826 * scratch[n / 2];
    // The start model may be rough (a closed-form start is a few mm off in radius, which is
    // several times that in range at grazing rays), so the first gate is never tighter than
    // outlier_threshold_m; later gates are never looser, and never pass a point farther than
    // outlier_threshold_m whatever its expected noise.
    const double z_threshold = stage == 0
                                   ? std::max(spread, pp.outlier_threshold_m)
                                   : std::clamp(spread, kMinThresholdM, pp.outlier_threshold_m);
    const double r_threshold = stage == 0 ? z_threshold : pp.outlier_threshold_m;
    int kept = 0;
    double sum_sq = 0.0;
    bool same_set = stage > 0;
    for (int i = 0; i < n; ++i) {
      // NaN is never an inlier.
      const bool inlier = (stage == 0 || std::abs(residuals[i] / sigma[i]) <= z_threshold) &&
                          std::abs(residuals[i]) <= r_threshold;
      fitter->SetWeight(i, inlier ? 1.0 / sigma[i] : 0.0);
      same_set = same_set && inlier == previous_inlier[i];
      previous_inlier[i] = inlier;
      if (inlier) {
        ++kept;
        sum_sq += residuals[i] * residuals[i];
      }
    }
    result.num_inliers = kept;
    if (kept < pp.min_inliers) return PoseStatus::kTooManyOutliers;
    // The model already solves this very inlier set (only the noise weights moved with it, by a
    // fraction of a per cent): another solve would return it again, so this gate is the last.
    if (stage == kSolves || same_set) {
      result.rms_residual_m = std::sqrt(sum_sq / kept);
      break;
    }
    const CylinderFitSummary summary = fitter->Fit(pp.residual, pp.max_iterations, model);
    result.iterations += summary.iterations;
    if (!summary.converged) return PoseStatus::kNoConvergence;
  }
  return PoseStatus::kOk;
}

void PipePoseEstimator::Impl::CorrectSamples(const EllipticCylinder& model) {
  multipath->FollowRadius(MeanRadius(model));
  for (int i = 0; i < samples.count; ++i) {
    const Eigen::Vector3d p = measured[i].cast<double>();
    const double range = p.norm();
    const double bias = multipath->Bias(model.rotation * p);
    samples.samples[i].point = (p * ((range - bias) / range)).cast<float>();
  }
  corrected = true;
}

PoseStatus PipePoseEstimator::Impl::RefitCorrected(EllipticCylinder& model) {
  for (int k = 0; k < kMultipathRefits; ++k) {
    if (corrected && multipath->Follows(MeanRadius(model))) break;
    CorrectSamples(model);
    const PoseStatus status = RobustFit(model);
    if (status != PoseStatus::kOk) return status;
  }
  return PoseStatus::kOk;
}

bool PipePoseEstimator::Impl::Plausible(const EllipticCylinder& model) const {
  const PoseParams& pp = params.pose;
  const PipePose pose = PoseFromCylinder(model);
  const bool diameters = pose.d_min >= pp.min_diameter_m && pose.d_max <= pp.max_diameter_m;
  const bool ovality = (pose.d_max - pose.d_min) <= pp.max_ovality * pose.d_max;
  // The lens must be inside the pipe, and the axis ahead of the camera.
  const bool inside = model.offset.dot(model.conic * model.offset) < 1.0;
  return diameters && ovality && inside && model.rotation(0, 0) > 0.0;
}

PipePoseEstimator::PipePoseEstimator(const Params& params) : impl_(new Impl(params)) {}
PipePoseEstimator::~PipePoseEstimator() {
  delete impl_;
}

void PipePoseEstimator::Reset() {
  impl_->has_previous = false;
  impl_->hints.Clear();
}

const PoseResult& PipePoseEstimator::Estimate(const Frame& frame) {
  return Estimate(frame, {impl_->params.bands.pose_near_m, impl_->params.bands.pose_far_m});
}

const PoseResult& PipePoseEstimator::Estimate(const Frame& frame, const PoseRange& range) {
  Impl& s = *impl_;
  const PoseParams& pp = s.params.pose;
  s.result = PoseResult{};
  BandParams bands = s.params.bands;
  bands.pose_near_m = range.near_m;
  bands.pose_far_m = range.far_m;
  // Warm sampling from the last trusted frame's pixels, tested against its model (selection
  // independent of this frame's range noise); the warm overload itself falls back to the cold
  // one-pass scheme when the hints do not apply to this frame and range.
  if (s.has_previous) {
    SampleBandPoints(frame, pp, bands, s.hints, s.previous, s.samples);
  } else {
    SampleBandPoints(frame, pp, bands, s.samples);
  }
  s.result.num_sampled = s.samples.count;
  if (s.samples.count < std::max(pp.min_inliers, 8) ||
      s.samples.band_count[0] < kMinPointsPerBand || s.samples.band_count[1] < kMinPointsPerBand)
    return s.Fail(PoseStatus::kTooFewPoints);
  if (s.multipath) {
    for (int i = 0; i < s.samples.count; ++i) s.measured[i] = s.samples.samples[i].point;
    s.corrected = false;
    // The previous frame's model predicts this frame's bias (warm start); a cold start fits the
    // measured ranges first and corrects afterwards (RefitCorrected).
    if (s.has_previous && s.multipath->radius() > 0.0) s.CorrectSamples(s.previous);
  }

  const Eigen::Vector3d gravity = frame.meta.gravity;
  const bool has_gravity = gravity.allFinite() && gravity.norm() > 1e-6;

  // Warm start from the previous trusted frame; when that fails (the pipe moved a lot, or the
  // previous model no longer fits), the closed-form initialisation.
  EllipticCylinder model;
  PoseStatus status = PoseStatus::kNoConvergence;
  if (s.has_previous) {
    model = s.previous;
    status = s.RobustFit(model);
    if (status == PoseStatus::kOk && s.multipath) status = s.RefitCorrected(model);
    if (status == PoseStatus::kOk && !s.Plausible(model)) status = PoseStatus::kImplausibleDiameter;
  }
  if (status != PoseStatus::kOk) {
    const Eigen::Vector3d down = has_gravity ? gravity : Eigen::Vector3d::UnitZ();
    if (!InitialCylinder(s.samples, down, pp.outlier_threshold_m, model))
      return s.Fail(PoseStatus::kTooFewPoints);
    status = s.RobustFit(model);
    if (status == PoseStatus::kOk && s.multipath) status = s.RefitCorrected(model);
    if (status == PoseStatus::kOk && !s.Plausible(model)) status = PoseStatus::kImplausibleDiameter;
  }
  if (status != PoseStatus::kOk) return s.Fail(status);

  // SPPE: the geometric frame is turned about the fitted axis so Z_S points along gravity
  // projected perpendicular to the axis. Gravity (nearly) along the axis — a vertical pipe —
  // leaves roll to the previous trusted frame, if there is one.
  EllipticCylinder scs;
  const bool aligned =
      (has_gravity && AlignRollTo(model, gravity, std::sin(pp.min_gravity_angle), scs)) ||
      (s.has_previous &&
       AlignRollTo(model, s.previous.rotation.row(2).transpose(), kContinuityMinSin, scs));
  if (!aligned) return s.Fail(PoseStatus::kNoGravity);

  s.result.status = PoseStatus::kOk;
  s.result.pose = PoseFromCylinder(scs);
  s.previous = scs;
  s.has_previous = true;
  RecordHints(s.samples, frame, s.hints);
  return s.result;
}

}  // namespace etde
