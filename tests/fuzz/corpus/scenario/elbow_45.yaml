# 45° long-radius elbow (R = 762 mm, l_E = 0.598 m) to the right. S_E at 6.0 m.
name: elbow_45
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 45, direction_deg: 0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
