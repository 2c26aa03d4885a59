name: s2_capsule
description: Scenario 2 - one static capsule lying across the path (along x, at the height of the task).
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.25, 0.0, 0.25], p1_m: [0.65, 0.0, 0.25], radius_m: 0.05}
