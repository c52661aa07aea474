#include "etde/params.h"

#include <string>

namespace etde {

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
}

void Visit(PoseRangeParams& p, ParamVisitor& v) {
  v.Flag("enabled", p.enabled,
         "cut the pose range before a predicted elbow start, or hold the last trusted pose");
  v.Real("feature_margin_m", p.feature_margin_m, 0.0, 2.0, "m",
         "kept between the cut pose range and the predicted elbow start S_E");
  v.Real("min_span_m", p.min_span_m, 0.002, 10.0, "m",
         "shortest pose range fitted; shorter and the last trusted pose is held");
  v.Real("max_hold_m", p.max_hold_m, 0.0, 100.0, "m", "longest odometer distance one pose is held");
  v.Flag("follow_feature", p.follow_feature,
         "the ETDE band's near end follows a predicted elbow start nearer than etde_near_m");
  v.Flag("assume_start_on_detection", p.assume_start_on_detection,
         "an elbow detected with its distance unknown is taken to start at etde_near_m");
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
  v.Real("cut_margin_m", p.cut_margin_m, 0.0, 1.0, "m",
         "outer outliers this near bands.etde_far_m mean the branch is cut off: unknown");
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
  VisitSection("detection", params.detection, v);
  VisitSection("elbow", params.elbow, v);
  VisitSection("tee", params.tee, v);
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
