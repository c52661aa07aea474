# A 1 km straight, then a 1.5D elbow to the right (S_E at 1000 m): long-run stability.
name: long_straight
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 1000.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 90, direction_deg: 0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
