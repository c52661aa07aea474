# An oval 20-inch pipe: D_max 494 mm, D_min 474 mm, D_max at 30° (SPPE's ovality), and the
# prototype's layout.
name: oval
pipe:
  d_max_m: 0.494
  d_min_m: 0.474
  ovality_angle_deg: 30
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 90, direction_deg: 0}
  - {type: straight, length_m: 6.0}
  - {type: tee, tee_type: smooth, branch_radius_m: 0.237, direction_deg: 0, branch_length_m: 6.0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
