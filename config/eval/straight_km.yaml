# At least one kilometre of plain straight pipe: every frame should say "straight". Frames every
# 0.2 m (2 m/s at 10 Hz, a typical PIG speed, §6.3.3) to keep the run to ~5,000 frames; the
# simulator's wobble, offsets, noise and dropouts are the defaults. Scored: 1,005 m.
name: straight_km
description: "1 km of plain straight pipe (false detections per km)"
cases:
  - name: straight_km
    description: "1010 m straight at 2 m/s, stations 5-1010 m"
    scenario: scenarios/straight_km.yaml
    from_m: 5.0
    seeds: [1]
