#include "etde/params.h"

#include <string>

namespace etde {

// Calibrated by tools/eval/calibrate_tracker.py on config/eval/tracker_training.yaml (step 1:
// a, b, c and the mean error on the training frames ≥ 0.5 m before the feature; step 2: the
// floors for 95 % 2σ coverage of the tracked errors at 0.8–1.2 m; docs/results.md "Feature
// tracker"). A floor of 0: the tracked errors there are within 2σ without one. A mean error for
// R_E only: none is modelled for θ, Δx is kept unbiased, and the tees' r_B mean error on the
// training suite (+0.6 %) did not carry over to other tees (docs/results.md).
// Order: {a, b, c, floor, bias, bias_edge}.
TrackerParams::TrackerParams()
    : odometry_sigma_per_m(0.01),
      pose_rms_ref_m(0.01),
      elbow_theta{DegToRad(0.3014), 0.0, DegToRad(0.00985), DegToRad(0.08329)},
      elbow_radius{0.004957, 0.0, 0.001523, 0.0, -0.00056, -0.0004945},
      elbow_distance{0.001418, 0.0, 0.0005027, 0.0},
      elbow_length{0.000114, 0.0, 0.02718, 0.005536},
      tee_theta{DegToRad(0.08848), DegToRad(0.329), DegToRad(0.02428), DegToRad(0.1895)},
      tee_radius{0.003236, 0.0, 0.003414, 0.002583},
      tee_distance{0.003129, 0.0, 0.001628, 0.00267},
      tee_length{0.003236, 0.0, 0.003414, 0.002583} {}

namespace {

void Visit(CameraParams& p, ParamVisitor& v) {
  v.Integer("width", p.width, 1, 4096, "sensor columns");
  v.Integer("height", p.height, 1, 4096, "sensor rows");
  v.AngleDeg("hfov_deg", p.hfov, 1.0, 170.0, "horizontal field of view");
  v.AngleDeg("vfov_deg", p.vfov, 1.0, 170.0, "vertical field of view");
  v.Real("rate_hz", p.rate_hz, 0.1, 120.0, "Hz", "frame rate");
  v.Real("min_range_m", p.min_range_m, 0.0, 10.0, "m", "nearest valid return");
  v.Real("max_range_m", p.max_range_m, 0.1, 50.0, "m", "farthest valid return");
}

void Visit(BandParams& p, ParamVisitor& v) {
  v.Real("pose_near_m", p.pose_near_m, 0.05, 10.0, "m", "near end of the pose band (§6.1)");
  v.Real("pose_far_m", p.pose_far_m, 0.05, 10.0, "m", "far end of the pose band (§6.1)");
  v.Real("etde_near_m", p.etde_near_m, 0.05, 10.0, "m", "near end of the ETDE band (§6.1)");
  v.Real("etde_far_m", p.etde_far_m, 0.05, 10.0, "m", "far end of the ETDE band (§6.1)");
}

void Visit(PoseParams& p, ParamVisitor& v) {
  v.Integer("num_points", p.num_points, 6, 256, "M: sampled points, M/2 per band (Table 4)");
  v.Real("band_thickness_m", p.band_thickness_m, 0.001, 1.0, "m", "δ_B (Table 4)");
  v.Enumeration("residual", p.residual, kPoseResidualNames,
                "along_ray (unbiased range error) or canonical (ellipse equation)");
  v.Integer("max_iterations", p.max_iterations, 1, 1000, "Levenberg-Marquardt iterations");
  v.Real("min_diameter_m", p.min_diameter_m, 0.01, 10.0, "m", "smallest plausible diameter");
  v.Real("max_diameter_m", p.max_diameter_m, 0.01, 10.0, "m", "largest plausible diameter");
  v.Real("max_ovality", p.max_ovality, 0.0, 1.0, "", "largest plausible (D_max-D_min)/D_max");
  v.Real("outlier_threshold_m", p.outlier_threshold_m, 0.001, 1.0, "m",
         "points farther than this from the fitted cylinder are rejected");
  v.Integer("min_inliers", p.min_inliers, 6, 4096, "fewest inliers for a trusted fit");
  v.Flag("weight_by_amplitude", p.weight_by_amplitude,
         "along_ray: weight residuals by 1/σ, σ ∝ range²/cos(incidence) (ToF amplitude)");
  v.AngleDeg("min_gravity_angle_deg", p.min_gravity_angle, 0.1, 89.0,
             "gravity nearer than this to the pipe axis leaves roll to the previous frame");
  v.Real("multipath_albedo", p.multipath_albedo, 0.0, 1.0, "",
         "along_ray: Lambertian albedo of the wall at the camera's wavelength, for the one-bounce "
         "multipath correction (0: none)");
  v.Real("multipath_frequency_1_hz", p.multipath_frequency_1_hz, 1e6, 1e9, "Hz",
         "camera's first modulation frequency (multipath correction)");
  v.Real("multipath_frequency_2_hz", p.multipath_frequency_2_hz, 1e6, 1e9, "Hz",
         "camera's second modulation frequency (multipath correction)");
}

void Visit(BendParams& p, ParamVisitor& v) {
  v.Flag("enabled", p.enabled,
         "carry the pose through an elbow by odometry and measure l_E from inside the bend");
  v.AngleDeg("wheel_angle_deg", p.wheel_angle, -180.0, 180.0,
             "odometer wheel contact direction in the camera Y-Z plane (90: bottom)");
  v.Flag("wheel_path", p.wheel_path,
         "correct the odometer in a bend for the wheel's path R_E - r cos(wheel - theta_E)");
}

void Visit(PoseRangeParams& p, ParamVisitor& v) {
  v.Flag("enabled", p.enabled,
         "cut the pose range before a predicted elbow or tee, or hold the last trusted pose");
  v.Real("feature_margin_m", p.feature_margin_m, 0.0, 2.0, "m",
         "kept between the cut pose range and the predicted elbow start S_E or tee opening");
  v.Real("min_span_m", p.min_span_m, 0.002, 10.0, "m",
         "shortest pose range fitted; shorter and the last trusted pose is held");
  v.Real("max_hold_m", p.max_hold_m, 0.0, 100.0, "m", "longest odometer distance one pose is held");
  v.Flag("follow_feature", p.follow_feature,
         "the ETDE band's near end follows a predicted elbow start nearer than etde_near_m");
  v.Flag("assume_start_on_detection", p.assume_start_on_detection,
         "an elbow detected with its distance unknown is taken to start at etde_near_m");
  v.Flag("before_tees", p.before_tees,
         "cut the pose range before a tee's branch opening (or beyond it), or hold, as before an "
         "elbow");
}

void Visit(DetectionParams& p, ParamVisitor& v) {
  v.Real("annulus_width_m", p.annulus_width_m, 0.001, 1.0, "m", "δ_r (Table 4)");
  v.Real("wall_margin_m", p.wall_margin_m, 0.0, 1.0, "m", "band around the wall that is pipe");
  v.Integer("num_inner_annuli", p.num_inner_annuli, 1, 100, "annuli inside the wall");
  v.Integer("num_outer_annuli", p.num_outer_annuli, 1, 100, "annuli outside the wall");
  v.Integer("min_points_per_annulus", p.min_points_per_annulus, 1, 1000000,
            "points that make an annulus occupied, counted at N_p = 1 (divided by N_p)");
  v.Integer("min_inner_annuli", p.min_inner_annuli, 1, 100, "occupied inner annuli for an elbow");
  v.Integer("min_outer_annuli", p.min_outer_annuli, 1, 100, "occupied outer annuli for a tee");
}

void Visit(ElbowParams& p, ParamVisitor& v) {
  v.Real("pipe_radius_m", p.pipe_radius_m, 0.01, 5.0, "m", "r_E (Table 4)");
  v.Enumeration("pipe_radius_source", p.pipe_radius_source, kPipeRadiusSourceNames,
                "r_E from the pose fit (measured) or pipe_radius_m (fixed)");
  v.Enumeration("direction_feature", p.direction_feature, kDirectionFeatureNames,
                "X-band centre for θ_E: circle_centre (fit) or centroid (the paper, §4.3.1)");
  v.Real("xband_width_m", p.xband_width_m, 0.001, 1.0, "m", "δ_xE (Table 4)");
  v.Real("plane_distance_m", p.plane_distance_m, 0.001, 1.0, "m", "δ_dE (Table 4)");
  v.Real("yband_width_m", p.yband_width_m, 0.001, 1.0, "m", "Y-band width for the tangent");
  v.Real("tangent_window_m", p.tangent_window_m, 0.0, 1.0, "m",
         "Y-band centroids used up to this far past the pipe axis (§4.3.2)");
  v.Integer("min_tangent_bands", p.min_tangent_bands, 3, 1000,
            "Y-band centroids needed for the tangent (§4.3.2)");
  v.Real("deviation_threshold_m", p.deviation_threshold_m, 0.001, 1.0, "m", "ΔR_E (§4.3.4)");
  v.Integer("min_points_per_band", p.min_points_per_band, 1, 100000,
            "points for a centroid (after skipping)");
}

void Visit(TeeParams& p, ParamVisitor& v) {
  v.AngleDeg("cband_width_deg", p.cband_width, 0.5, 90.0, "δ_αT (Table 4)");
  v.Integer("min_points_per_band", p.min_points_per_band, 1, 100000,
            "points for an occupied C-band (after skipping)");
  v.Enumeration("direction_feature", p.direction_feature, kTeeDirectionFeatureNames,
                "θ_T: run_mean (weighted mean over the bright run) or peak_point (the paper)");
  v.Enumeration("radius_feature", p.radius_feature, kTeeRadiusFeatureNames,
                "r_B: along_ray_fit (circumcircle refined on the branch wall) or circumcircle "
                "(the paper)");
  v.Real("cut_margin_m", p.cut_margin_m, 0.0, 1.0, "m",
         "outer outliers this near bands.etde_far_m mean the branch is cut off: unknown");
}

// One SigmaModel as the keys NAME_sigma, NAME_sigma_per_m, NAME_sigma_edge, NAME_floor, NAME_bias,
// NAME_bias_edge (with `unit` appended), or, for an angle, the first four in degrees: θ has no bias
// model (about the pipe axis every direction is alike, so its error has no common sign).
void VisitSigma(std::string_view name, SigmaModel& m, bool angle, std::string_view unit,
                ParamVisitor& v) {
  const std::string base(name);
  if (angle) {
    v.AngleDeg(base + "_sigma_deg", m.sigma, 0.0, 90.0, "per-frame σ at distance 0");
    v.AngleDeg(base + "_sigma_per_m_deg", m.sigma_per_m, 0.0, 90.0, "per-frame σ growth per m");
    v.AngleDeg(base + "_sigma_edge_deg", m.sigma_edge, 0.0, 90.0,
               "per-frame σ growth with 1 m / (visible extent + 0.05 m)");
    v.AngleDeg(base + "_floor_deg", m.floor, 0.0, 90.0, "σ fusion does not average out");
    return;
  }
  const std::string suffix = unit == "m" ? "_m" : "_rel";
  v.Real(base + "_sigma" + suffix, m.sigma, 0.0, 10.0, unit, "per-frame σ at distance 0");
  v.Real(base + "_sigma_per_m" + suffix, m.sigma_per_m, 0.0, 10.0, unit,
         "per-frame σ growth per metre of distance");
  v.Real(base + "_sigma_edge" + suffix, m.sigma_edge, 0.0, 10.0, unit,
         "per-frame σ growth with 1 m / (visible extent + 0.05 m)");
  v.Real(base + "_floor" + suffix, m.floor, 0.0, 10.0, unit, "σ fusion does not average out");
  v.Real(base + "_bias" + suffix, m.bias, -10.0, 10.0, unit,
         "per-frame mean error, removed before fusing");
  v.Real(base + "_bias_edge" + suffix, m.bias_edge, -10.0, 10.0, unit,
         "per-frame mean error growth with 1 m / (visible extent + 0.05 m)");
}

void Visit(TrackerParams& p, ParamVisitor& v) {
  v.Flag("enabled", p.enabled, "track detected elbows and tees (fused parameters with σ)");
  v.Real("gate_sigma", p.gate_sigma, 0.5, 100.0, "σ", "χ² gates (association, fusion) at this");
  v.Integer("max_rejections", p.max_rejections, 1, 1000,
            "a parameter gated out this often in a row restarts from the newest measurement");
  v.Integer("confirm_detections", p.confirm_detections, 1, 1000,
            "detections before a track is confirmed");
  v.Real("tentative_timeout_m", p.tentative_timeout_m, 0.0, 100.0, "m",
         "a tentative track not detected over this odometer distance is dropped");
  v.Real("lost_after_m", p.lost_after_m, 0.0, 1000.0, "m",
         "a confirmed track with unknown distance is closed after this without a detection");
  v.Real("close_margin_m", p.close_margin_m, 0.0, 100.0, "m",
         "a track is closed when its distance is below -(length + this)");
  v.Real("min_update_distance_m", p.min_update_distance_m, -10.0, 10.0, "m",
         "detections nearer than this belong to the track but are not fused");
  v.Real("odometry_sigma_per_m", p.odometry_sigma_per_m, 0.0, 1.0, "m",
         "odometer random walk: distance variance grows by this squared per metre");
  v.Real("pose_rms_ref_m", p.pose_rms_ref_m, 1e-6, 1.0, "m",
         "evidence factor sqrt(1 + (pose rms residual / this)^2) on every per-frame σ");
  VisitSigma("elbow_theta", p.elbow_theta, true, "", v);
  VisitSigma("elbow_radius", p.elbow_radius, false, "", v);
  VisitSigma("elbow_distance", p.elbow_distance, false, "m", v);
  VisitSigma("elbow_length", p.elbow_length, false, "", v);
  VisitSigma("tee_theta", p.tee_theta, true, "", v);
  VisitSigma("tee_radius", p.tee_radius, false, "", v);
  VisitSigma("tee_distance", p.tee_distance, false, "m", v);
  VisitSigma("tee_length", p.tee_length, false, "", v);
}

template <typename Section>
void VisitSection(std::string_view name, Section& section, ParamVisitor& v) {
  v.BeginSection(name);
  Visit(section, v);
  v.EndSection();
}

}  // namespace

void VisitCameraParams(CameraParams& camera, ParamVisitor& v) {
  Visit(camera, v);
}

void VisitParams(Params& params, ParamVisitor& v) {
  VisitSection("camera", params.camera, v);
  VisitSection("bands", params.bands, v);
  v.Integer("point_skip", params.point_skip, 1, 1024, "N_p: process one point in N_p (§5)");
  VisitSection("pose", params.pose, v);
  VisitSection("pose_range", params.pose_range, v);
  VisitSection("bend", params.bend, v);
  VisitSection("detection", params.detection, v);
  VisitSection("elbow", params.elbow, v);
  VisitSection("tee", params.tee, v);
  VisitSection("tracker", params.tracker, v);
}

std::string CheckParamsConsistency(const Params& p) {
  const BandParams& b = p.bands;
  if (!(b.pose_near_m < b.pose_far_m))
    return "bands.pose_near_m must be less than bands.pose_far_m";
  if (!(b.etde_near_m < b.etde_far_m))
    return "bands.etde_near_m must be less than bands.etde_far_m";
  if (2.0 * p.pose.band_thickness_m > b.pose_far_m - b.pose_near_m)
    return "pose.band_thickness_m: two bands must fit between bands.pose_near_m and pose_far_m";
  if (2.0 * p.pose.band_thickness_m > p.pose_range.min_span_m)
    return "pose_range.min_span_m: two pose.band_thickness_m bands must fit in it";
  if (!(p.pose.min_diameter_m < p.pose.max_diameter_m))
    return "pose.min_diameter_m must be less than pose.max_diameter_m";
  if (!(p.camera.min_range_m < p.camera.max_range_m))
    return "camera.min_range_m must be less than camera.max_range_m";
  if (p.pose.min_inliers > p.pose.num_points)
    return "pose.min_inliers must not exceed pose.num_points";
  return {};
}

}  // namespace etde
