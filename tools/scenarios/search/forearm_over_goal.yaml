name: search_forearm_over_goal
description: Search candidate - a forearm held still 10 cm above the place position, across it; the hand has to come in under it and stop within the margin's reach of it.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 0.0, p0_m: [0.30, -0.35, 0.50], p1_m: [0.65, -0.35, 0.50]}
