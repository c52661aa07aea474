# etde parameters: defaults are the RT-ETDE paper's Table 4 and §6.1 values.
# Units are SI (metres, hertz); angles are degrees in keys ending in _deg.
# Each comment gives the meaning, the source and [allowed range unit].
# Override any key on the command line: --set section.key=value

# ToF camera: LUCID Helios2 defaults (docs/glossary.md), 640x480, 69x51 deg, 10 Hz
camera:
  # sensor columns [1..4096]
  width: 640
  # sensor rows [1..4096]
  height: 480
  # horizontal field of view [1..170 deg]
  hfov_deg: 69
  # vertical field of view [1..170 deg]
  vfov_deg: 51
  # frame rate [0.1..120 Hz]
  rate_hz: 10
  # nearest valid return [0..10 m]
  min_range_m: 0.1
  # farthest valid return [0.1..50 m]
  max_range_m: 8.3

# X-ranges of the camera-frame cloud used by each stage (§6.1)
bands:
  # near end of the pose band (§6.1) [0.05..10 m]
  pose_near_m: 0.5
  # far end of the pose band (§6.1) [0.05..10 m]
  pose_far_m: 1.2
  # near end of the ETDE band (§6.1) [0.05..10 m]
  etde_near_m: 1.2
  # far end of the ETDE band (§6.1) [0.05..10 m]
  etde_far_m: 2

# N_p: process one point in N_p (§5) [1..1024]
point_skip: 8

# Camera pose and pipe diameter fit (§4.1, SPPE / RU-EPD), Table 4
pose:
  # M: sampled points, M/2 per band (Table 4) [6..256]
  num_points: 64
  # δ_B (Table 4) [0.001..1 m]
  band_thickness_m: 0.05
  # along_ray (unbiased range error) or canonical (ellipse equation) [one of: along_ray canonical]
  residual: along_ray
  # Levenberg-Marquardt iterations [1..1000]
  max_iterations: 30
  # smallest plausible diameter [0.01..10 m]
  min_diameter_m: 0.05
  # largest plausible diameter [0.01..10 m]
  max_diameter_m: 2
  # largest plausible (D_max-D_min)/D_max [0..1]
  max_ovality: 0.1
  # points farther than this from the fitted cylinder are rejected [0.001..1 m]
  outlier_threshold_m: 0.03
  # fewest inliers for a trusted fit [6..4096]
  min_inliers: 32
  # along_ray: weight residuals by 1/σ, σ ∝ range²/cos(incidence) (ToF amplitude) [true or false]
  weight_by_amplitude: true
  # gravity nearer than this to the pipe axis leaves roll to the previous frame [0.1..89 deg]
  min_gravity_angle_deg: 10
  # along_ray: Lambertian albedo of the wall at the camera's wavelength, for the one-bounce multipath correction (0: none) [0..1]
  multipath_albedo: 0
  # camera's first modulation frequency (multipath correction) [1e+06..1e+09 Hz]
  multipath_frequency_1_hz: 108358600
  # camera's second modulation frequency (multipath correction) [1e+06..1e+09 Hz]
  multipath_frequency_2_hz: 90298900

# Feature-aware pose range before an elbow or tee (PoseRangePolicy, not in the paper)
pose_range:
  # cut the pose range before a predicted elbow or tee, or hold the last trusted pose [true or false]
  enabled: true
  # kept between the cut pose range and the predicted elbow start S_E or tee opening [0..2 m]
  feature_margin_m: 0.1
  # shortest pose range fitted; shorter and the last trusted pose is held [0.002..10 m]
  min_span_m: 0.2
  # longest odometer distance one pose is held [0..100 m]
  max_hold_m: 1
  # the ETDE band's near end follows a predicted elbow start nearer than etde_near_m [true or false]
  follow_feature: true
  # an elbow detected with its distance unknown is taken to start at etde_near_m [true or false]
  assume_start_on_detection: true
  # cut the pose range before a tee's branch opening (or beyond it), or hold, as before an elbow [true or false]
  before_tees: true

# Through the elbow: pose carried by odometry, l_E from inside (BendNavigator)
bend:
  # carry the pose through an elbow by odometry and measure l_E from inside the bend [true or false]
  enabled: true
  # odometer wheel contact direction in the camera Y-Z plane (90: bottom) [-180..180 deg]
  wheel_angle_deg: 90
  # correct the odometer in a bend for the wheel's path R_E - r cos(wheel - theta_E) [true or false]
  wheel_path: true

# Elbow / tee detection by concentric annuli (§4.2), Table 4
detection:
  # δ_r (Table 4) [0.001..1 m]
  annulus_width_m: 0.02
  # band around the wall that is pipe [0..1 m]
  wall_margin_m: 0.02
  # annuli inside the wall [1..100]
  num_inner_annuli: 5
  # annuli outside the wall [1..100]
  num_outer_annuli: 5
  # points that make an annulus occupied, counted at N_p = 1 (divided by N_p) [1..1000000]
  min_points_per_annulus: 48
  # occupied inner annuli for an elbow [1..100]
  min_inner_annuli: 2
  # occupied outer annuli for a tee [1..100]
  min_outer_annuli: 2

# Elbow estimation (§4.3), Table 4
elbow:
  # r_E (Table 4) [0.01..5 m]
  pipe_radius_m: 0.2421
  # r_E from the pose fit (measured) or pipe_radius_m (fixed) [one of: measured fixed]
  pipe_radius_source: measured
  # X-band centre for θ_E: circle_centre (fit) or centroid (the paper, §4.3.1) [one of: circle_centre centroid]
  direction_feature: circle_centre
  # δ_xE (Table 4) [0.001..1 m]
  xband_width_m: 0.1
  # δ_dE (Table 4) [0.001..1 m]
  plane_distance_m: 0.05
  # Y-band width for the tangent [0.001..1 m]
  yband_width_m: 0.02
  # Y-band centroids used up to this far past the pipe axis (§4.3.2) [0..1 m]
  tangent_window_m: 0.06
  # Y-band centroids needed for the tangent (§4.3.2) [3..1000]
  min_tangent_bands: 4
  # ΔR_E (§4.3.4) [0.001..1 m]
  deviation_threshold_m: 0.03
  # points for a centroid (after skipping) [1..100000]
  min_points_per_band: 5

# T-junction estimation (§4.4), Table 4
tee:
  # δ_αT (Table 4) [0.5..90 deg]
  cband_width_deg: 5
  # points for an occupied C-band (after skipping) [1..100000]
  min_points_per_band: 3
  # θ_T: run_mean (weighted mean over the bright run) or peak_point (the paper) [one of: run_mean peak_point]
  direction_feature: run_mean
  # r_B: along_ray_fit (circumcircle refined on the branch wall) or circumcircle (the paper) [one of: along_ray_fit circumcircle]
  radius_feature: along_ray_fit
  # outer outliers this near bands.etde_far_m mean the branch is cut off: unknown [0..1 m]
  cut_margin_m: 0.01

# Tracked features: per-frame estimates fused per elbow / tee with sigma (FeatureTracker, not in the paper); sigma model from tools/eval/calibrate_tracker.py
tracker:
  # track detected elbows and tees (fused parameters with σ) [true or false]
  enabled: true
  # χ² gates (association, fusion) at this [0.5..100 σ]
  gate_sigma: 3
  # a parameter gated out this often in a row restarts from the newest measurement [1..1000]
  max_rejections: 3
  # detections before a track is confirmed [1..1000]
  confirm_detections: 3
  # a tentative track not detected over this odometer distance is dropped [0..100 m]
  tentative_timeout_m: 0.5
  # a confirmed track with unknown distance is closed after this without a detection [0..1000 m]
  lost_after_m: 2.5
  # a track is closed when its distance is below -(length + this) [0..100 m]
  close_margin_m: 0.2
  # detections nearer than this belong to the track but are not fused [-10..10 m]
  min_update_distance_m: 0
  # odometer random walk: distance variance grows by this squared per metre [0..1 m]
  odometry_sigma_per_m: 0.01
  # evidence factor sqrt(1 + (pose rms residual / this)^2) on every per-frame σ [1e-06..1 m]
  pose_rms_ref_m: 0.01
  # per-frame σ at distance 0 [0..90 deg]
  elbow_theta_sigma_deg: 0.3014
  # per-frame σ growth per m [0..90 deg]
  elbow_theta_sigma_per_m_deg: 0
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..90 deg]
  elbow_theta_sigma_edge_deg: 0.00985
  # σ fusion does not average out [0..90 deg]
  elbow_theta_floor_deg: 0.08329
  # per-frame σ at distance 0 [0..10]
  elbow_radius_sigma_rel: 0.004957
  # per-frame σ growth per metre of distance [0..10]
  elbow_radius_sigma_per_m_rel: 0
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..10]
  elbow_radius_sigma_edge_rel: 0.001523
  # σ fusion does not average out [0..10]
  elbow_radius_floor_rel: 0
  # per-frame mean error, removed before fusing [-10..10]
  elbow_radius_bias_rel: -0.00056
  # per-frame mean error growth with 1 m / (visible extent + 0.05 m) [-10..10]
  elbow_radius_bias_edge_rel: -0.0004945
  # per-frame σ at distance 0 [0..10 m]
  elbow_distance_sigma_m: 0.001418
  # per-frame σ growth per metre of distance [0..10 m]
  elbow_distance_sigma_per_m_m: 0
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..10 m]
  elbow_distance_sigma_edge_m: 0.0005027
  # σ fusion does not average out [0..10 m]
  elbow_distance_floor_m: 0
  # per-frame mean error, removed before fusing [-10..10 m]
  elbow_distance_bias_m: 0
  # per-frame mean error growth with 1 m / (visible extent + 0.05 m) [-10..10 m]
  elbow_distance_bias_edge_m: 0
  # per-frame σ at distance 0 [0..10]
  elbow_length_sigma_rel: 0.000114
  # per-frame σ growth per metre of distance [0..10]
  elbow_length_sigma_per_m_rel: 0
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..10]
  elbow_length_sigma_edge_rel: 0.02718
  # σ fusion does not average out [0..10]
  elbow_length_floor_rel: 0.005536
  # per-frame mean error, removed before fusing [-10..10]
  elbow_length_bias_rel: 0
  # per-frame mean error growth with 1 m / (visible extent + 0.05 m) [-10..10]
  elbow_length_bias_edge_rel: 0
  # per-frame σ at distance 0 [0..90 deg]
  tee_theta_sigma_deg: 0.08848
  # per-frame σ growth per m [0..90 deg]
  tee_theta_sigma_per_m_deg: 0.329
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..90 deg]
  tee_theta_sigma_edge_deg: 0.02428
  # σ fusion does not average out [0..90 deg]
  tee_theta_floor_deg: 0.1895
  # per-frame σ at distance 0 [0..10]
  tee_radius_sigma_rel: 0.003236
  # per-frame σ growth per metre of distance [0..10]
  tee_radius_sigma_per_m_rel: 0
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..10]
  tee_radius_sigma_edge_rel: 0.003414
  # σ fusion does not average out [0..10]
  tee_radius_floor_rel: 0.002583
  # per-frame mean error, removed before fusing [-10..10]
  tee_radius_bias_rel: 0
  # per-frame mean error growth with 1 m / (visible extent + 0.05 m) [-10..10]
  tee_radius_bias_edge_rel: 0
  # per-frame σ at distance 0 [0..10 m]
  tee_distance_sigma_m: 0.003129
  # per-frame σ growth per metre of distance [0..10 m]
  tee_distance_sigma_per_m_m: 0
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..10 m]
  tee_distance_sigma_edge_m: 0.001628
  # σ fusion does not average out [0..10 m]
  tee_distance_floor_m: 0.00267
  # per-frame mean error, removed before fusing [-10..10 m]
  tee_distance_bias_m: 0
  # per-frame mean error growth with 1 m / (visible extent + 0.05 m) [-10..10 m]
  tee_distance_bias_edge_m: 0
  # per-frame σ at distance 0 [0..10]
  tee_length_sigma_rel: 0.003236
  # per-frame σ growth per metre of distance [0..10]
  tee_length_sigma_per_m_rel: 0
  # per-frame σ growth with 1 m / (visible extent + 0.05 m) [0..10]
  tee_length_sigma_edge_rel: 0.003414
  # σ fusion does not average out [0..10]
  tee_length_floor_rel: 0.002583
  # per-frame mean error, removed before fusing [-10..10]
  tee_length_bias_rel: 0
  # per-frame mean error growth with 1 m / (visible extent + 0.05 m) [-10..10]
  tee_length_bias_edge_rel: 0
