# A kilometre of plain straight 20-inch pipe (the prototype's pipe, r = 242.1 mm) for counting
# false detections (config/eval/straight_km.yaml). 1010 m so that the scored stretch, which
# ends where the run does, is a full kilometre from a start at 5 m.
name: straight_km
description: "1010 m of plain straight pipe"
segments:
  - {type: straight, length_m: 1010.0}
trajectory:
  speed_m_s: 2.0
