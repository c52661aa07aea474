# Down elbow into a vertical straight with a tee whose branch points along that straight's SCS
# Z (θ_T = 90°), i.e. back toward the first straight's direction (parallel-transported Z).
name: vertical_tee
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 90, direction_deg: 90}
  - {type: straight, length_m: 4.0}
  - {type: tee, tee_type: smooth, branch_radius_m: 0.2421, direction_deg: 90, branch_length_m: 3.0}
  - {type: straight, length_m: 4.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
