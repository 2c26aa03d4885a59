name: s6_target_in_box
description: Negative control - a long box whose top lies 2 cm above the place position, so the target itself lies inside it and cannot be reached without collision.
episode_s: 8.0
expect_infeasible: true
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
scene:
  boxes:
    - {center_m: [0.45, -0.35, 0.15], half_extents_m: [0.40, 0.12, 0.12], quat_wxyz: [1, 0, 0, 0]}
