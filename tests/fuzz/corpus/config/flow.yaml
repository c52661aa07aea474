{pose: {num_points: 64}, elbow: {}}
