name: search_wall_before_goal
description: Search candidate - a low wall 12 cm before the place position, its top 7 cm above the task's height; the hand goes over it and comes down close behind it.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../scenes/workcell.yaml]
scene:
  boxes:
    - {center_m: [0.45, -0.21, 0.16], half_extents_m: [0.35, 0.02, 0.16]}
