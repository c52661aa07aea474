# The pull-rig's rope in front of the lens (the paper's experiment 3, §6.4.1, Fig. 27): a thin,
# very bright occluder; the paper's tee direction was 21° off with it. Prototype, 2.5-14.0 m.
name: rope
description: "rope occluder in front of the lens"
defaults:
  seeds: [1]
cases:
  - {name: rope, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 14.0,
     set: ["physics.rope.enabled=true"]}
