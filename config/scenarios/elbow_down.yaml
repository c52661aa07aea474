# 90° 1.5D elbow (R = 762 mm) with direction θ_E = 90° (down). S_E at 6.0 m.
# After a down/up bend the next straight is vertical: its SCS Z is transported (README).
name: elbow_down
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 90, direction_deg: 90}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
