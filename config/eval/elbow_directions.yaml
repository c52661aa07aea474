# Elbow direction every 30° (θ_E = -150 ... 180°; docs/conventions.md: 0 right, 90 down, -90 up),
# the prototype's 90° 1.5D elbow (S_E at station 6.0 m, l_E 1.197 m), run from 3.5 m before S_E
# through the bend to 1.0 m into the following straight. Default noise, multipath off.
name: elbow_directions
description: "90 deg 1.5D elbow, direction every 30 deg"
defaults:
  seeds: [1]
cases:
  - {name: elbow_dir_-150, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=-150"]}
  - {name: elbow_dir_-120, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=-120"]}
  - {name: elbow_dir_-90, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=-90"]}
  - {name: elbow_dir_-60, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=-60"]}
  - {name: elbow_dir_-30, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=-30"]}
  - {name: elbow_dir_0, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=0"]}
  - {name: elbow_dir_30, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=30"]}
  - {name: elbow_dir_60, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=60"]}
  - {name: elbow_dir_90, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=90"]}
  - {name: elbow_dir_120, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=120"]}
  - {name: elbow_dir_150, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=150"]}
  - {name: elbow_dir_180, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.direction_deg=180"]}
