# Tees: equal (r_B = r = 242.1 mm) and reducing (20 x 12 inch, r_B = 152.4 mm, NPS 12 STD),
# smooth fittings and shaft (hot-tapped) tees, branch to the right; and the equal smooth tee's
# branch down, left and up. The prototype's tee piece starts at station 13.197 m (O_T = 13.336 m
# for the equal tee, 13.426 m for the reducing one); each run goes from 9.8 m (3.5 m before the
# equal tee's O_T, in the straight after the elbow) to 13.6 m. Default noise, multipath off.
name: tees
description: "equal / reducing, smooth / shaft tees; branch directions"
defaults:
  seeds: [1]
cases:
  - {name: tee_equal_smooth, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6}
  - {name: tee_reducing_smooth, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.branch_radius_m=0.1524"]}
  - {name: tee_equal_shaft, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.tee_type=shaft"]}
  - {name: tee_reducing_shaft, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.tee_type=shaft", "segments.3.branch_radius_m=0.1524"]}
  - {name: tee_dir_90, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.direction_deg=90"]}
  - {name: tee_dir_180, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.direction_deg=180"]}
  - {name: tee_dir_-90, scenario: ../scenarios/prototype.yaml, from_m: 9.8, to_m: 13.6,
     set: ["segments.3.direction_deg=-90"]}
