# Depth noise: the simulator's noise model (σ grows as the signal weakens) scaled by 0.5, 1
# (default) and 2, on the prototype from 2.5 m to 14.0 m (the elbow and the tee).
name: noise
description: "depth noise x0.5 / x1 / x2 on the prototype"
defaults:
  seeds: [1]
cases:
  - {name: noise_low, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 14.0,
     set: ["physics.depth_noise.scale=0.5"]}
  - {name: noise_default, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 14.0,
     set: ["physics.depth_noise.scale=1"]}
  - {name: noise_high, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 14.0,
     set: ["physics.depth_noise.scale=2"]}
