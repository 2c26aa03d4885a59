name: s1_free
description: Scenario 1 - pick-and-place with no obstacle but the work cell (the table and the two boxes).
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
