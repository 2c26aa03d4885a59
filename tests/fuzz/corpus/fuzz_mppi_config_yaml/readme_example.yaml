{samples: 1000, weights: {goal_position: 200}}
