# Bend radius: 1D (R_E 508 mm, B16.28 short radius), 1.5D (762 mm, the prototype), 3D (1524 mm)
# and 5D (2540 mm) 90° bends of NPS 20 (docs/glossary.md, Sources: "Pipe fittings"),
# direction 0 (right).
# Run from 3.5 m before S_E (station 6.0 m) through the bend (l_E = R_E pi/2: 0.798 / 1.197 /
# 2.394 / 3.990 m) to 1.0 m into the following straight. Default noise, multipath off.
name: bends
description: "90 deg bends of 1D / 1.5D / 3D / 5D radius"
defaults:
  seeds: [1]
cases:
  - {name: bend_1D, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 7.8,
     set: ["segments.1.bend_radius_m=0.508"]}
  - {name: bend_1.5D, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 8.2,
     set: ["segments.1.bend_radius_m=0.762"]}
  - {name: bend_3D, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 9.4,
     set: ["segments.1.bend_radius_m=1.524"]}
  - {name: bend_5D, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 11.0,
     set: ["segments.1.bend_radius_m=2.540"]}
