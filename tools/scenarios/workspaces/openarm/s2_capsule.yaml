# s2_capsule redrawn for OpenArm (mapped by ../openarm.yaml like the shipped one): the capsule 0.10 m
# further from the base, whose capsule in OpenArm's model (the Panda's has none there) came within
# the planner's margin of its inner end at the start and the goal, and start and goal 5 cm
# further out, for OpenArm's hand (a capsule of radius 5.5 cm across the fingers, 10 cm long:
# twice the Panda's, mapped back).
name: s2_capsule
description: Scenario 2 - one static capsule lying across the path (along x, at the height of the task).
episode_s: 8.0
start: {position_m: [0.45, 0.40, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.40, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../../scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.35, 0.0, 0.25], p1_m: [0.75, 0.0, 0.25], radius_m: 0.05}
