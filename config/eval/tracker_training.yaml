# Training suite of the feature tracker's per-frame σ model (tracker.* in config/etde.yaml):
# tools/eval/calibrate_tracker.py fits it on the frames of these runs (etde-eval --frames-csv).
# Geometry and seeds differ from the evaluation suites (default, bends, tees, ...: seed 1), so
# the evaluation there is out of sample: bend radii 1.2D / 2D / 4D, directions between the
# evaluation's 30° steps, a 60° bend, tees at other directions and branch radius, seeds 2 and 3.
name: tracker_training
description: "calibration of the tracker's sigma model (other geometry and seeds)"
defaults:
  seeds: [2, 3]
cases:
  - {name: train_bend_1.2D, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 6.3,
     set: ["segments.1.bend_radius_m=0.610"]}
  - {name: train_bend_2D, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 6.3,
     set: ["segments.1.bend_radius_m=1.016"]}
  - {name: train_bend_4D, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 6.3,
     set: ["segments.1.bend_radius_m=2.032"]}
  - {name: train_elbow_60deg, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 6.3,
     set: ["segments.1.bend_angle_deg=60"]}
  - {name: train_elbow_dir_45, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 6.3,
     set: ["segments.1.direction_deg=45"]}
  - {name: train_elbow_dir_-105, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 6.3,
     set: ["segments.1.direction_deg=-105"]}
  - {name: train_elbow_dir_165, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 6.3,
     set: ["segments.1.direction_deg=165"]}
  - {name: train_tee_dir_45, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.direction_deg=45"]}
  - {name: train_tee_dir_-135, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.direction_deg=-135"]}
  - {name: train_tee_reducing_dir_120, scenario: ../scenarios/prototype.yaml, from_m: 9.8,
     to_m: 13.6, set: ["segments.3.branch_radius_m=0.2", "segments.3.direction_deg=120"]}
  - {name: train_tee_shaft_dir_-60, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.tee_type=shaft", "segments.3.direction_deg=-60"]}
