# Reducing tee 20 x 12 inch: branch r_B = 152.4 mm (12-inch STD bore ≈ 304.8 mm) to the right.
# O_T = 6.0 + 0.381 − 0.1524 = 6.2286 m.
name: tee_reducing
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: tee, tee_type: smooth, branch_radius_m: 0.1524, direction_deg: 0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
