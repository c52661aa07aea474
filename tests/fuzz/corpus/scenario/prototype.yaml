# The paper's prototype pipeline (§6.1, Fig. 15): 20-inch pipe (r = 242.1 mm, Table 4), a 6 m
# straight, a 90° 1.5D elbow (R_E = 762 mm, l_E = 1.196 m) to the right, a 6 m straight, an
# equal tee (r_B = r) with its branch to the right, and a 6 m straight; the branch itself is the
# fourth 6 m pipe (closed at its far end). Robot at 0.5 m/s, camera at 10 Hz.
# Stations: S_E = 6.000 m, elbow end 7.197 m, tee piece 13.197..13.959 m, O_T = 13.336 m,
# E_T = 13.820 m, end 19.959 m. Every key not given takes the default of README.md.
name: prototype
description: "RT-ETDE prototype pipeline (Sec. 6.1, Fig. 15)"
pipe:
  d_max_m: 0.4842
  d_min_m: 0.4842
  ovality_angle_deg: 0
segments:
  - {type: straight, length_m: 6.0}
  - {type: elbow, bend_radius_m: 0.762, bend_angle_deg: 90, direction_deg: 0}
  - {type: straight, length_m: 6.0}
  - {type: tee, tee_type: smooth, branch_radius_m: 0.2421, direction_deg: 0,
     length_m: 0.762, branch_offset_m: 0.381, branch_length_m: 6.0}
  - {type: straight, length_m: 6.0}
trajectory:
  speed_m_s: 0.5
  roll_deg: 0
camera:
  rate_hz: 10
