# The prototype with every sensor effect off and no wobble: exact geometry (algorithm checks).
name: ideal
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 90, direction_deg: 0}
  - {type: straight, length_m: 6.0}
  - {type: tee, tee_type: smooth, branch_radius_m: 0.2421, direction_deg: 0, branch_length_m: 6.0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
  pitch_amplitude_deg: 0
  yaw_amplitude_deg: 0
  dy_amplitude_m: 0
  dz_amplitude_m: 0
camera:
  rate_hz: 10
physics:
  intensity: {noise: false}
  depth_noise: {enabled: false}
  invalid: {enabled: false}
  flying_pixels: {enabled: false}
  multipath: {enabled: false}
  dropouts: {enabled: false}
odometer: {noise_m: 0}
imu: {gravity_noise_deg: 0}
