# s4_pocket redrawn for OpenArm (mapped by ../openarm.yaml like the shipped one): the inner post
# 6 cm further from the base, whose capsule in OpenArm's model (the Panda's has none there) came
# within the planner's margin at the start, and the window grown to pass OpenArm's hand (a capsule
# of radius 5.5 cm across the fingers, 10 cm long: twice the Panda's, mapped back) with the margin
# on both sides: 0.44 m wide (posts at x 0.32 and 0.82), 0.45 m tall below the posts' tops (the bar
# at z 0.10), the ball 0.12 m higher than the shipped one (z 0.64).
name: s4_pocket
description: Scenario 4 - four primitives forming a non-convex pocket across the path (a low bar, two posts and a ball above the window).
episode_s: 10.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../../scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.34, 0.0, 0.10], p1_m: [0.80, 0.0, 0.10], radius_m: 0.04}
    - {p0_m: [0.32, 0.0, 0.0], p1_m: [0.32, 0.0, 0.52], radius_m: 0.03}
    - {p0_m: [0.82, 0.0, 0.0], p1_m: [0.82, 0.0, 0.52], radius_m: 0.03}
  spheres:
    - {center_m: [0.62, 0.0, 0.64], radius_m: 0.05}
