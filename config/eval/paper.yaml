# The paper's experiment (§6.1, Fig. 19-20): the prototype pipeline (6 m straight, 90° 1.5D
# elbow to the right, 6 m straight, equal tee to the right, 6 m straight) run whole at the four
# entry roll angles 0/90/180/270°, default noise, multipath off.
name: paper
description: "prototype pipeline at entry roll 0/90/180/270 deg (Sec. 6.1)"
defaults:
  seeds: [1]
cases:
  - {name: paper_roll0, scenario: ../scenarios/prototype.yaml, set: ["trajectory.roll_deg=0"]}
  - {name: paper_roll90, scenario: ../scenarios/prototype.yaml, set: ["trajectory.roll_deg=90"]}
  - {name: paper_roll180, scenario: ../scenarios/prototype.yaml, set: ["trajectory.roll_deg=180"]}
  - {name: paper_roll270, scenario: ../scenarios/prototype.yaml, set: ["trajectory.roll_deg=270"]}
