# 90° 3D bend (R = 1524 mm) to the right in the 20-inch pipe; otherwise as the prototype's first
# half. S_E at 6.0 m. Sweep the direction with --set segments.1.direction_deg=...
name: bend_3d
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 1.524, bend_angle_deg: 90, direction_deg: 0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
