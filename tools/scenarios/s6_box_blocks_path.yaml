name: s6_box_blocks_path
description: Scenario 6 (negative control) - a long box stands across the direct path, between the pick and the place, wider and taller than the arm reaches, so the target behind it cannot be reached without contact.
episode_s: 8.0
expect_infeasible: true
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
scene:
  # A partition 3 cm thick at y = -0.21 (faces at -0.195 and -0.225: 12.5 cm before the target,
  # 19.5 cm from the base axis), 2.4 m long and from z = -0.85 to 1.55. Every point of the plane
  # y = -0.21 the TCP can reach (within 1.09 m of the shoulder, the sum of the Panda's joint
  # offsets) lies inside it, so the TCP cannot cross to the target's side. The hand at the target
  # would be clear of it, the arm holding it there not: the base stands on this side
  # (tests/tools/scenario_test.cpp).
  boxes:
    - {center_m: [0.0, -0.21, 0.35], half_extents_m: [1.20, 0.015, 1.20], quat_wxyz: [1, 0, 0, 0]}
