// Every tunable of the RT-ETDE framework, with the paper's Table 4 and §6.1 values as defaults.
// Units are SI (metres, radians) in code; config files write angles in degrees (`_deg` keys).
#pragma once

#include <numbers>
#include <string>
#include <string_view>

#include "etde/param_visitor.h"

namespace etde {

constexpr double DegToRad(double deg) {
  return deg * std::numbers::pi / 180.0;
}
constexpr double RadToDeg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

// The ToF camera (LUCID Helios2 defaults, docs/glossary.md).
struct CameraParams {
  int width = 640;
  int height = 480;
  double hfov = DegToRad(69.0);
  double vfov = DegToRad(51.0);
  double rate_hz = 10.0;
  double min_range_m = 0.1;  // nearest valid return
  double max_range_m = 8.3;  // range mode limit
};

// §6.1: X-ranges of the point cloud used for pose estimation and for ETDE.
struct BandParams {
  double pose_near_m = 0.5;
  double pose_far_m = 1.2;
  double etde_near_m = 1.2;
  double etde_far_m = 2.0;
};

enum class PoseResidual { kAlongRay = 0, kCanonical = 1 };
constexpr std::string_view kPoseResidualNames[] = {"along_ray", "canonical"};

// §4.1 and the SPPE/RU-EPD fit (docs/glossary.md).
struct PoseParams {
  int num_points = 64;             // M, Table 4: points sampled in two bands (M/2 each)
  double band_thickness_m = 0.05;  // δ_B, Table 4
  PoseResidual residual = PoseResidual::kAlongRay;
  int max_iterations = 30;
  double min_diameter_m = 0.05;  // a fit outside [min, max] is implausible
  double max_diameter_m = 2.0;
  double max_ovality = 0.1;           // (D_max - D_min) / D_max above this is implausible
  double outlier_threshold_m = 0.03;  // points farther than this from the model are rejected
  // Fewer inliers than this and the fit is not trusted. M/2: a model explaining fewer than half
  // of the cells has likely fitted wrong points (docs/results.md, "pose.min_inliers").
  int min_inliers = 32;
  // along_ray only: weight each residual by the inverse of its expected range noise,
  // σ ∝ range²/cos(incidence) (the ToF amplitude model, docs/glossary.md), so the fit is maximum-
  // likelihood under range-dependent noise. The canonical residual is always unweighted.
  bool weight_by_amplitude = true;
  // Gravity closer than this to the pipe axis (vertical pipe): roll is unobservable from it.
  double min_gravity_angle = DegToRad(10.0);
  // along_ray only: one-bounce multipath correction (etde/multipath_bias.h). The wall's
  // Lambertian albedo ρ at the camera's wavelength (the fraction of the light a wall patch
  // re-emits; 0: no correction) and the camera's two modulation frequencies. Each sample's range
  // is shortened by the bias the indirect light gives a straight pipe of the fitted radius.
  double multipath_albedo = 0.0;
  double multipath_frequency_1_hz = 108.3586e6;
  double multipath_frequency_2_hz = 90.2989e6;
};

// Feature-aware pose range (PoseRangePolicy, pose_range_policy.h). Once an elbow's start S_E is
// predicted inside the pose range, its curved wall tilts the §4.1 fit by degrees
// (docs/results.md, "pose_range itself"). The far end is cut to the predicted S_E − margin while
// the range keeps min_span_m; below that the last trusted pose is held (the camera is assumed to
// keep its attitude in the pipe) for at most max_hold_m of odometer. Tees are not tracked: the
// fit's outlier rejection already removes a branch opening (a tilt of about 0.1°).
struct PoseRangeParams {
  bool enabled = true;  // false: the paper's fixed bands.pose_near_m..pose_far_m
  // Kept between the cut pose range and the predicted S_E: the Δx_E scatter before the cut
  // (p95 ≈ 0.1 m) and the camera pitch moving X_C of the band's wall points (r·sin 1° ≈ 4 mm).
  double feature_margin_m = 0.1;
  // Shortest range fitted: two δ_B = 0.05 m bands with 0.1 m between them. Below 0.2 m the fit's
  // tilt grows past what a held pose drifts (measured: docs/results.md), so holding is better.
  double min_span_m = 0.2;
  // Longest odometer distance a pose is held (then the configured range is fitted again). The
  // simulator's wobble (pitch ±0.5° per 1.7 m, yaw ±0.5° per 2.3 m, lens ±5 mm) changes the
  // attitude by at most ≈1° over 1 m; 1 m covers a hold from S_E − (pose_near + min_span +
  // margin) = 0.8 m down to S_E − margin.
  double max_hold_m = 1.0;
  // While an elbow is predicted nearer than bands.etde_near_m, the ETDE band's near end follows
  // it down to S_E − margin (not below pose_near_m): near S_E the evidence EDE needs lies nearer
  // than 1.2 m (the tangent point T_E at S_E + sqrt(r² + 2 R_E r), 0.65 m for a 1.5D bend; the
  // following straight's wall at S_E + R_E + r for a 90° bend, 0.73 m for 1D). Only elbow points
  // and (S_E − margin..S_E) straight wall enter the band that way.
  bool follow_feature = true;
  // An elbow detected while its Δx_E is unknown (the tangent point T_E = S_E + sqrt(r² + 2 R_E r)
  // lies beyond etde_far_m: 1.14 m past S_E for a 5D bend, so Δx_E is measured only from
  // S_E < 0.87 m, when the configured pose range is already 0.3 m into the bend and tilts the
  // fit by degrees) is taken to start at etde_near_m until a measured Δx_E replaces it. The
  // detection's inner outliers lie in the ETDE band, and first detections come at Δx_E well
  // beyond etde_near_m (docs/results.md), so the assumption errs early (a cut or hold of a
  // still straight range), not late.
  bool assume_start_on_detection = true;
  // Cut or hold before a tee as before an elbow (the opening O_T..O_T + l_T predicted from Δx_T
  // and l_T). The fit's outlier rejection removes a branch opening in one end band only while
  // enough of that band is left: an equal tee's opening takes up to half of it, and the fit then
  // fails (docs/results.md, "The 98 straight-pipe pose failures").
  bool before_tees = true;
};

// Through the elbow (BendNavigator, bend_navigator.h): the pose carried along the estimated
// torus by odometry once the odometer passes S_E, l_E measured from inside (§4.3.4).
// The odometer's wheel rolls on the wall, not the centreline: in a bend its path has radius
// R_E − r cos(ω − θ_E), ω the wheel's contact direction in the SCS (the camera-frame direction
// wheel_angle rotated by the pose's roll), so the arc travelled on the centreline is the
// odometer's times R_E / (R_E − r cos(ω − θ_E)) (up to ±32 % for a 1.5D bend).
struct BendParams {
  bool enabled = true;  // false: no navigator (frames past S_E fit the pose as before)
  double wheel_angle = DegToRad(90.0);  // odometer wheel contact direction, camera Y–Z plane
  bool wheel_path = true;               // correct the odometer for the wheel's path in the bend
};

// §4.2: concentric annuli in the SCS Y-Z plane.
// Point counts scale with the point skipping N_p, so the annulus threshold is given as the count
// at full resolution (N_p = 1); the detector uses ceil(min_points_per_annulus / N_p), at least 1.
// wall_margin_m: a straight-pipe wall point deviates radially by about σ_range·sin α (α ≤ 11° in
// the 1.2–2.0 m band, so ≤ 0.2 σ_range) plus the pose error (a 0.1° axis error is 3.5 mm at
// 2 m); 20 mm keeps a straight pipe with σ_range up to ~2 cm and ovality (modelled by the
// fitted ellipse) free of outliers.
struct DetectionParams {
  double annulus_width_m = 0.02;  // δ_r, Table 4
  double wall_margin_m = 0.02;    // band around the wall that counts as on-pipe (depth noise)
  int num_inner_annuli = 5;       // annuli inside the wall, r - margin - k δ_r
  int num_outer_annuli = 5;       // annuli outside the wall, r + margin + k δ_r
  // At N_p = 1: an annulus is occupied at ≥ this count / N_p. Not in Table 4. On the simulator's
  // straight-pipe suites false detections stop between 8 and 16, so 48 keeps a 3× margin, low
  // enough that a reducing tee (r_B = 0.6 r) is still seen ≥ 1.4 m ahead (docs/results.md).
  int min_points_per_annulus = 48;
  int min_inner_annuli = 2;  // elbow when at least this many inner annuli are occupied
  int min_outer_annuli = 2;  // tee when at least this many outer annuli are occupied
};

// §4.3: elbow estimation.
// Where r_E comes from: the pose fit's wall radius in the elbow direction (measured, default),
// or the fixed pipe_radius_m (Table 4's 242.1 mm).
enum class PipeRadiusSource { kMeasured = 0, kFixed = 1 };
constexpr std::string_view kPipeRadiusSourceNames[] = {"measured", "fixed"};

// What each X-band contributes to the direction (§4.3.1, see elbow_direction.h).
enum class DirectionFeature { kCircleCentre = 0, kCentroid = 1 };
constexpr std::string_view kDirectionFeatureNames[] = {"circle_centre", "centroid"};

struct ElbowParams {
  double pipe_radius_m = 0.2421;  // r_E, Table 4 (nominal; the pose fit measures it)
  PipeRadiusSource pipe_radius_source = PipeRadiusSource::kMeasured;
  DirectionFeature direction_feature = DirectionFeature::kCircleCentre;
  double xband_width_m = 0.10;          // δ_xE, Table 4
  double plane_distance_m = 0.05;       // δ_dE, Table 4
  double yband_width_m = 0.02;          // Y-band width for the tangent (§4.3.2)
  double tangent_window_m = 0.06;       // Y-band centroids up to this far past the axis (u > 0)
  int min_tangent_bands = 4;            // centroids needed for the tangent's circle fit
  double deviation_threshold_m = 0.03;  // ΔR_E, §4.3.4
  int min_points_per_band = 5;          // points for a centroid (after skipping)
};

// §4.4: tee estimation. θ_T (§4.4.1, see tee_estimator.cc): the intensity-weighted mean
// direction of the outer outliers in the run of occupied C-bands around the brightest band
// (run_mean, default), or the paper's single highest-intensity point (peak_point).
enum class TeeDirectionFeature { kRunMean = 0, kPeakPoint = 1 };
constexpr std::string_view kTeeDirectionFeatureNames[] = {"run_mean", "peak_point"};
// r_B (§4.4.2): the paper's circumcircle refined by the along-ray fit of the branch cylinder
// (along_ray_fit, default; etde/branch_fit.h), or the circumcircle alone (circumcircle).
enum class TeeRadiusFeature { kAlongRayFit = 0, kCircumcircle = 1 };
constexpr std::string_view kTeeRadiusFeatureNames[] = {"along_ray_fit", "circumcircle"};

struct TeeParams {
  double cband_width = DegToRad(5.0);  // δ_αT, Table 4
  int min_points_per_band = 3;         // an occupied C-band (after skipping)
  TeeDirectionFeature direction_feature = TeeDirectionFeature::kRunMean;
  TeeRadiusFeature radius_feature = TeeRadiusFeature::kAlongRayFit;
  // The branch is cut off by the ETDE band's far end when at least an annulus threshold of
  // outer outliers lies within this of it: its far wall is then missing and θ_T, r_B, Δx_T
  // are unknown (detection stands).
  double cut_margin_m = 0.01;
};

// Tracked features (FeatureTracker, feature_tracker.h). Per-frame σ of a parameter at distance
// d with the feature visible over e metres of the ETDE band beyond its far point (an elbow's
// tangent point T_E, a tee's E_T): (sigma + sigma_per_m·d + sigma_edge·(1 m)/(e + 0.05 m))·g,
// relative to the value for radius and length; floor: the part of the error fusion does not
// average out; bias + bias_edge·(1 m)/(e + 0.05 m): the per-frame estimator's mean error at
// that visible extent, removed before fusing (relative to the estimate for radius and length;
// none for θ). Calibrated by tools/eval/calibrate_tracker.py on
// config/eval/tracker_training.yaml (docs/results.md).
struct SigmaModel {
  double sigma = 0.0;
  double sigma_per_m = 0.0;
  double sigma_edge = 0.0;
  double floor = 0.0;
  double bias = 0.0;
  double bias_edge = 0.0;
};

struct TrackerParams {
  // The defaults (the calibration) are in params.cc, so a new calibration rebuilds one file.
  TrackerParams();
  bool enabled = true;
  double gate_sigma = 3.0;  // χ² gates at this many σ (1 degree of freedom)
  int max_rejections = 3;   // gated out this often in a row: re-initialised from the newest
  int confirm_detections = 3;
  double tentative_timeout_m = 0.5;  // a tentative track undetected this far is dropped
  // A confirmed track with Δx unknown is closed after this much odometer without a detection:
  // the feature was at most bands.etde_far_m (2.0 m) ahead when last seen, so it has been reached.
  double lost_after_m = 2.5;
  double close_margin_m = 0.2;         // closed when Δx < −(l + this)
  double min_update_distance_m = 0.0;  // no fusion from here on (at or inside the feature)
  double odometry_sigma_per_m = 0.0;   // random walk of the odometer: σ² grows by this² per m
  double pose_rms_ref_m = 0.0;         // evidence factor g = √(1 + (rms / this)²)
  // θ in radians (written in degrees), distance in metres, radius and length relative.
  SigmaModel elbow_theta, elbow_radius, elbow_distance, elbow_length;
  SigmaModel tee_theta, tee_radius, tee_distance, tee_length;
};

struct Params {
  CameraParams camera;
  BandParams bands;
  int point_skip = 8;  // N_p, §5: one point in every N_p is processed
  PoseParams pose;
  PoseRangeParams pose_range;
  BendParams bend;
  DetectionParams detection;
  ElbowParams elbow;
  TeeParams tee;
  TrackerParams tracker;
};

// Describes every field of Params to `visitor` (keys as in config/etde.yaml).
void VisitParams(Params& params, ParamVisitor& visitor);
// Describes the camera section's fields alone (the simulator's scenarios reuse these keys).
void VisitCameraParams(CameraParams& camera, ParamVisitor& visitor);

// Cross-field checks a single field's range cannot express (e.g. pose_near < pose_far).
// Returns an empty string when consistent, else a message naming the keys involved.
std::string CheckParamsConsistency(const Params& params);

}  // namespace etde
