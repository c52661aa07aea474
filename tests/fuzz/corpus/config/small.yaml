pose:
  num_points: 128
