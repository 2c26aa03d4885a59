name: search_narrow_slot
description: Search candidate - the place position at the bottom of a slot between two walls 30 cm apart (open above); the hand comes down between them, 6 cm from each.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../scenes/workcell.yaml]
scene:
  boxes:
    - {center_m: [0.45, -0.18, 0.2], half_extents_m: [0.20, 0.02, 0.2]}
    - {center_m: [0.45, -0.52, 0.2], half_extents_m: [0.20, 0.02, 0.2]}
