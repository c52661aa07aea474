# Equal tee alone (r_B = r = 242.1 mm), branch to the right; O_T = 6.1389 m. Sweep with
# --set segments.1.direction_deg=... and --set trajectory.roll_deg=...
name: tee_equal
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: tee, tee_type: smooth, branch_radius_m: 0.2421, direction_deg: 0, branch_length_m: 3.0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
