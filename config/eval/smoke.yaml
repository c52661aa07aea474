# A tiny suite for the end-to-end smoke test (tests/eval, label eval): the approach to the
# prototype's elbow (S_E at station 6.0 m) from 2.1 m to 1.0 m ahead, one seed, 23 frames.
# Not a measurement: the figures come from the real suites (default, robustness).
name: smoke
description: "prototype elbow approach, 23 frames (smoke test only)"
cases:
  - name: smoke_elbow
    description: "prototype, 2.1 m to 1.0 m before S_E"
    scenario: ../scenarios/prototype.yaml
    from_m: 3.9
    to_m: 5.0
    seeds: [1]
