# 90° 1.5D elbow (R = 762 mm) with direction θ_E = 180° (left). S_E at 6.0 m.
name: elbow_left
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 90, direction_deg: 180}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
