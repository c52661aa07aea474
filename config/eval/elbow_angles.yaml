# Bend angle: 45° and 90° long-radius (1.5D, R_E 762 mm) elbows, direction 0 (right);
# l_E = R_E × angle = 0.598 m and 1.197 m. Run from 3.5 m before S_E (6.0 m) through the bend
# to 1.0 m into the following straight.
name: elbow_angles
description: "45 and 90 deg 1.5D elbows"
defaults:
  seeds: [1]
cases:
  - {name: elbow_45deg, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 7.6,
     set: ["segments.1.bend_angle_deg=45"]}
  - {name: elbow_90deg, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.bend_angle_deg=90"]}
