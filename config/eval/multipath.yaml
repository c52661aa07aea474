# Multipath off and on (the simulator's range bias in concave regions: elbow insides, the tee
# opening; default strength), on the prototype from 2.5 m to 14.0 m. The paper blames
# multipath for its -28 % R_E (§6.3.2); the table shows the resulting bias as it is.
name: multipath
description: "multipath off / on on the prototype"
defaults:
  seeds: [1]
cases:
  - {name: multipath_off, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 14.0,
     set: ["physics.multipath.enabled=false"]}
  - {name: multipath_on, scenario: ../scenarios/prototype.yaml, from_m: 2.5, to_m: 14.0,
     set: ["physics.multipath.enabled=true"]}
