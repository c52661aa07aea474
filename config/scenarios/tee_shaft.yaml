# Shaft (hot-tapped) tee: an 8-inch branch stub (r_B = 101.6 mm, 0.3 m from the axis to its
# closed end), upward (θ_T = −90°). O_T = 6.0 + 0.381 − 0.1016 = 6.2794 m.
name: tee_shaft
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: tee, tee_type: shaft, branch_radius_m: 0.1016, direction_deg: -90}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
