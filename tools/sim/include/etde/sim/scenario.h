// A simulated pipeline run: the pipe, its sequence of straights, elbows and tees, the PIG's
// trajectory, its odometer and IMU, the camera and the ToF physics. Loaded from YAML
// (config/scenarios/README.md documents every key) or built in code:
//   Scenario s;                       // defaults: prototype pipe, no segments
//   s.segments = {Segment::Straight(6.0), Segment::Elbow(0.762, DegToRad(90), 0.0)};
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "etde/param_visitor.h"
#include "etde/params.h"

namespace etde::sim {

enum class SegmentKind { kStraight = 0, kElbow = 1, kTee = 2 };
inline constexpr std::string_view kSegmentKindNames[] = {"straight", "elbow", "tee"};

// §3.1, Fig. 3b,c: a smooth tee is a fitting; a shaft tee is a hot-tapped branch (short stub).
enum class TeeType { kSmooth = 0, kShaft = 1 };
inline constexpr std::string_view kTeeTypeNames[] = {"smooth", "shaft"};

// One piece of the pipeline. Directions are θ = atan2(z_S, y_S) in the SCS of the pipe at the
// piece's start (docs/conventions.md): 0 right, +90° down, ±180° left, −90° up.
struct Segment {
  SegmentKind kind = SegmentKind::kStraight;
  double length_m = 6.0;             // straight: length; tee: length of the run piece
  double bend_radius_m = 0.762;      // elbow: R_E (centreline radius)
  double bend_angle = DegToRad(90);  // elbow: bend angle, radians (l_E = R_E × angle)
  double direction = 0.0;            // elbow θ_E / tee θ_T, radians
  double branch_radius_m = 0.2421;   // tee: r_B (inner radius of the branch)
  double branch_offset_m = 0.381;    // tee: branch axis station from the tee start (B16.9 C-E)
  double branch_length_m = 1.0;      // tee: main axis to the branch's end (closed by a blind cap)
  TeeType tee_type = TeeType::kSmooth;

  static Segment Straight(double length_m);
  static Segment Elbow(double bend_radius_m, double bend_angle, double direction);
  // Run length 2×branch_offset; `branch_length_m` defaults per type (smooth 1.0 m, shaft 0.3 m).
  static Segment Tee(double branch_radius_m, double direction, TeeType type = TeeType::kSmooth,
                     double branch_offset_m = 0.381);

  double CentrelineLength() const;  // arc length along the centreline
};

// The pipe's inner cross-section (all straights and tee runs; elbows use the mean radius).
struct PipeSpec {
  double d_max_m = 0.4842;  // inner diameters (20-inch prototype, r = 242.1 mm, Table 4)
  double d_min_m = 0.4842;
  double ovality_angle = 0.0;  // direction of D_max in each straight's SCS Y-Z plane, radians
  double reflectivity = 0.5;   // wall albedo (relative)
  double MeanRadius() const { return 0.25 * (d_max_m + d_min_m); }
};

// The PIG's motion relative to the local (parallel-transported) centreline frame.
// Wobbles are sinusoids over travelled distance: amplitude·sin(2π s / wavelength + phase).
struct TrajectorySpec {
  double speed_m_s = 0.5;  // §6.1: ≈ 0.5 m/s; PIGs up to 6 m/s
  double roll = 0.0;       // roll at entry, radians (the paper runs 0/90/180/270°)
  double roll_rate = 0.0;  // slow roll drift, radians per metre
  double pitch_amplitude = DegToRad(0.5);
  double pitch_wavelength_m = 1.7;
  double pitch_phase = 0.0;
  double yaw_amplitude = DegToRad(0.5);
  double yaw_wavelength_m = 2.3;
  double yaw_phase = DegToRad(90);
  double dy_offset_m = 0.0;  // mean lens offset from the axis (SCS-like local frame)
  double dz_offset_m = 0.0;
  double dy_amplitude_m = 0.005;
  double dy_wavelength_m = 1.3;
  double dy_phase = 0.0;
  double dz_amplitude_m = 0.005;
  double dz_wavelength_m = 1.9;
  double dz_phase = DegToRad(45);
};

struct OdometerSpec {
  double scale_error = 0.0;           // relative (0.01 = reads 1 % long); slip makes it negative
  double noise_m = 0.002;             // white noise per reading, metres (1σ)
  double wheel_angle = DegToRad(90);  // wheel contact direction in the camera Y-Z plane
  bool elbow_path = true;             // the wheel rolls a shorter/longer arc in elbows (§6.2)
};

struct ImuSpec {
  double gravity_noise = DegToRad(0.2);  // per-axis noise of the unit gravity vector (1σ), rad
};

// How multipath is simulated: the old range bias ∝ concavity, or the one-bounce indirect light
// of a two-frequency camera (etde/tof_multipath.h).
enum class MultipathModel { kConcavity = 0, kOneBounce = 1 };
inline constexpr std::string_view kMultipathModelNames[] = {"concavity", "one_bounce"};

// Every ToF effect, each switchable (config/scenarios/README.md gives the sources).
struct PhysicsSpec {
  // Amplitude a = reflectivity · cos(incidence) / (range / 1 m)²; intensity = gain · a.
  double intensity_gain = 1000.0;
  double intensity_saturation = 65535.0;
  bool intensity_noise = true;
  double intensity_noise_rel = 0.05;  // relative 1σ
  // Depth noise σ = clamp(sigma_unit / a, floor, max): grows as the signal weakens.
  bool depth_noise = true;
  double depth_sigma_unit_m = 0.0005;  // σ at amplitude 1 (1 m, normal incidence, albedo 1)
  double depth_sigma_floor_m = 0.0005;
  double depth_sigma_max_m = 0.1;
  double depth_noise_scale = 1.0;  // multiplies σ (noise sweeps)
  // Invalid returns.
  bool invalid_returns = true;
  double max_incidence = DegToRad(87.0);  // grazing: larger angles give no return
  double min_amplitude = 0.004;           // weaker returns are dropped
  // Flying (mixed) pixels at depth edges.
  bool flying_pixels = true;
  double flying_edge_m = 0.05;      // neighbour range jump that makes an edge
  double flying_probability = 0.5;  // chance an edge pixel mixes with its neighbour
  // Multipath: range bias in concave regions, bias = multipath_bias_m × concavity (0..1).
  bool multipath = false;
  double multipath_bias_m = 0.03;      // > 0 longer (indirect paths), < 0 pulls points inward
  double multipath_noise = 1.0;        // extra σ factor: σ × (1 + multipath_noise × concavity)
  double multipath_tee_width_m = 0.1;  // main-wall band around the tee opening that is concave
  MultipathModel multipath_model = MultipathModel::kConcavity;
  // one_bounce: the modulation frequencies (6 f0 and 5 f0, f0 = c / (2 · 8.3 m): their common
  // period is the 8.3 m mode's unambiguous range) and the patch and receiver grids in pixels.
  double multipath_frequency_1_hz = 108.3586e6;
  double multipath_frequency_2_hz = 90.2989e6;
  int multipath_patch_px = 20;
  int multipath_receiver_px = 10;
  // Circumferential girth welds: an inward root bead (raised cosine, height × width) at every
  // joint between pieces and every `weld_spacing_m` along each straight from its start.
  bool welds = false;
  double weld_spacing_m = 12.0;
  double weld_height_m = 0.002;
  double weld_width_m = 0.012;
  double weld_albedo_factor = 1.0;
  // Reflectivity patches on the wall (dirt, paint, wet film): patch k lies at a pseudo-random
  // place within [k·spacing, (k+1)·spacing) and angle; k mod 3 = 0 dark, 1 bright, 2 wet
  // (diffuse albedo × wet factor, plus a specular lobe gain · cos^n(2·incidence) / range²).
  bool reflectivity_patches = false;
  double patch_spacing_m = 1.0;
  double patch_length_m = 0.3;
  double patch_arc = DegToRad(90.0);
  double patch_dark_factor = 0.2;
  double patch_bright_factor = 3.0;
  double patch_wet_factor = 0.7;
  double patch_specular_gain = 2.0;
  double patch_specular_exponent = 20.0;
  // Near-range saturation: pixels whose amplitude exceeds this give no return.
  bool saturation = false;
  double saturation_amplitude = 1.5;
  // Random dropouts.
  bool dropouts = true;
  double dropout_probability = 0.002;
  // A rope in front of the lens (the paper's pull-rig, §6.4.1, Fig. 27): a thin cylinder
  // from an anchor near the lens, in the camera frame.
  bool rope = false;
  double rope_radius_m = 0.005;
  double rope_anchor_x_m = 0.12;
  double rope_anchor_y_m = 0.04;
  double rope_anchor_z_m = 0.05;
  double rope_yaw = DegToRad(2.0);     // rope direction from the camera X axis
  double rope_pitch = DegToRad(-6.0);  // negative: the rope sags toward +Z (down)
  double rope_length_m = 4.0;
  double rope_reflectivity = 4.0;  // retro-reflective: very high intensity
};

struct TruthSpec {
  double lookahead_m = 10.0;  // features farther ahead (along X_S) are not listed
};

struct Scenario {
  std::string name;
  std::string description;
  PipeSpec pipe;
  std::vector<Segment> segments;
  TrajectorySpec trajectory;
  OdometerSpec odometer;
  ImuSpec imu;
  PhysicsSpec physics;
  CameraParams camera;  // the camera block (defaults: Helios2, the main config's camera keys)
  TruthSpec truth;

  double RunLength() const;  // sum of the segments' centreline lengths
};

// Describes the scalar blocks of a scenario (pipe, trajectory, odometer, imu, physics, truth,
// camera) to `visitor`; keys as in config/scenarios/README.md.
void VisitScenarioBlocks(Scenario& scenario, ParamVisitor& visitor);
// Describes one segment's fields for its kind (the kind itself is the key `type`).
void VisitSegment(Segment& segment, ParamVisitor& visitor);

// Cross-field checks (camera inside the pipe, tee fits its run, bends not folding back...).
// Returns "" when consistent, else a message naming the keys involved.
std::string CheckScenario(const Scenario& scenario);

// Loads a scenario file, then applies `overrides` ("key.path=value"; list elements by index,
// e.g. "segments.1.direction_deg=90", "trajectory.roll_deg=180") in order. Every key is checked
// (type, range, unknown keys) and CheckScenario runs last. Throws etde::io::ConfigError naming
// the file, line and key.
Scenario LoadScenario(const std::filesystem::path& file,
                      std::span<const std::string> overrides = {});

}  // namespace etde::sim
