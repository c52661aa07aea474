// Every tunable of the RT-ETDE framework, with the paper's Table 4 and §6.1 values as defaults.
// Units are SI (metres, radians) in code; config files write angles in degrees (`_deg` keys).
#pragma once

#include <numbers>
#include <string>
#include <string_view>

#include "etde/param_visitor.h"

namespace etde {

constexpr double DegToRad(double deg) { return deg * std::numbers::pi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / std::numbers::pi; }

// The ToF camera (LUCID Helios2 defaults, reference.md).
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

// §4.1 and the SPPE/RU-EPD fit (reference.md).
struct PoseParams {
  int num_points = 64;            // M, Table 4: points sampled in two bands (M/2 each)
  double band_thickness_m = 0.05; // δ_B, Table 4
  PoseResidual residual = PoseResidual::kAlongRay;
  int max_iterations = 30;
  double min_diameter_m = 0.05;   // a fit outside [min, max] is implausible
  double max_diameter_m = 2.0;
  double max_ovality = 0.1;       // (D_max - D_min) / D_max above this is implausible
  double outlier_threshold_m = 0.03;  // points farther than this from the model are rejected
  int min_inliers = 16;           // fewer inliers than this and the fit is not trusted
};

// §4.2: concentric annuli in the SCS Y-Z plane.
struct DetectionParams {
  double annulus_width_m = 0.02;  // δ_r, Table 4
  double wall_margin_m = 0.02;    // band around the wall that counts as on-pipe (depth noise)
  int num_inner_annuli = 5;       // annuli inside the wall, r - margin - k δ_r
  int num_outer_annuli = 5;       // annuli outside the wall, r + margin + k δ_r
  int min_points_per_annulus = 8; // an annulus "contains" the feature above this count
  int min_inner_annuli = 2;       // elbow when at least this many inner annuli are occupied
  int min_outer_annuli = 2;       // tee when at least this many outer annuli are occupied
};

// §4.3: elbow estimation.
struct ElbowParams {
  double pipe_radius_m = 0.2421;       // r_E, Table 4 (nominal; the pose fit measures it)
  double xband_width_m = 0.10;         // δ_xE, Table 4
  double plane_distance_m = 0.05;      // δ_dE, Table 4
  double yband_width_m = 0.02;         // Y-band width for the tangent (§4.3.2)
  double deviation_threshold_m = 0.03; // ΔR_E, §4.3.4
  int min_points_per_band = 5;
};

// §4.4: tee estimation.
struct TeeParams {
  double cband_width = DegToRad(5.0);  // δ_αT, Table 4
  int min_points_per_band = 3;
};

struct Params {
  CameraParams camera;
  BandParams bands;
  int point_skip = 8;  // N_p, §5: one point in every N_p is processed
  PoseParams pose;
  DetectionParams detection;
  ElbowParams elbow;
  TeeParams tee;
};

// Describes every field of Params to `visitor` (keys as in config/etde.yaml).
void VisitParams(Params& params, ParamVisitor& visitor);

// Cross-field checks a single field's range cannot express (e.g. pose_near < pose_far).
// Returns an empty string when consistent, else a message naming the keys involved.
std::string CheckParamsConsistency(const Params& params);

}  // namespace etde
