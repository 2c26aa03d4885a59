# s3_long_capsule redrawn for OpenArm (mapped by ../openarm.yaml like the shipped one): the capsule's
# inner end 0.14 m further from the base, 7 cm from OpenArm's base capsule once mapped (the Panda's
# model has none there), and start and goal 5 cm further out, for OpenArm's hand (a capsule of
# radius 5.5 cm across the fingers, 10 cm long: twice the Panda's, mapped back). Start and goal
# clear the capsule beyond the planner's margin; the gap at the base stays too narrow to pass.
name: s3_long_capsule
description: Scenario 3 - an elongated, thicker capsule across the whole reachable width; going around its ends is no longer possible.
episode_s: 8.0
start: {position_m: [0.45, 0.40, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.40, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../../scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.34, 0.0, 0.28], p1_m: [0.95, 0.0, 0.28], radius_m: 0.06}
