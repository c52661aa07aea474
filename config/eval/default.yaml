# The default suites of issue 5 ("default noise, multipath off, the paper's bands"): the
# paper's experiment, elbow directions every 30°, 1D/1.5D/3D/5D bends, 45°/90° elbows, the tees
# and a kilometre of straight pipe, with the acceptance targets checked over all of them.
# The pipeline runs with config/etde.yaml (or --config/--set) unchanged.
name: default
description: "paper + elbow directions + bends + elbow angles + tees + 1 km straight"
targets: true
include: [paper.yaml, elbow_directions.yaml, bends.yaml, elbow_angles.yaml, tees.yaml,
          straight_km.yaml]
