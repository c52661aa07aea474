# Conditions away from the defaults: noise levels, multipath on/off, the rope occluder.
name: robustness
description: "noise levels, multipath, rope occluder"
include: [noise.yaml, multipath.yaml, rope.yaml]
