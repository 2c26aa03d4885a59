name: search_thin_rod
description: Search candidate - a thin rod (1.5 cm) across the path at the task's height, 70 cm long; a brief cut through it costs a penalty little, going over it costs time.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.15, 0.0, 0.25], p1_m: [0.85, 0.0, 0.25], radius_m: 0.015}
