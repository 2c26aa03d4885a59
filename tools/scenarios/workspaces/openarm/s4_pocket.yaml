# s4_pocket redrawn for OpenArm (mapped by ../openarm.yaml like the shipped one). The bar stays
# at the shipped one's height, across the path at z 0.22; the rest moves:
# - the inner post 6 cm further from the base: its capsule in OpenArm's model (the Panda's has
#   none there) came within the planner's margin at the start;
# - the window grown to pass OpenArm's hand (a capsule of radius 5.5 cm across the fingers, 10 cm
#   long: twice the Panda's, mapped back) with the margin on both sides: 0.44 m wide (posts at
#   x 0.32 and 0.82);
# - the ball above the window raised to z 0.95 (shipped 0.52). Elbow up with the hand pointing
#   down, OpenArm's wrist stands 0.19-0.24 m straight above its TCP (0.38-0.48 m mapped back), so
#   the ball above the window's middle at z 0.64 met the wrist wherever the hand cleared the inner
#   post: both methods stopped 21 cm short of the goal in 10 of 10 trials, pinned between the bar
#   (then at z 0.10), the post and the ball. At z 0.95 both methods pass, 10 of 10; at 0.88
#   COSMIK passed in 1 of 3 trials.
name: s4_pocket
description: Scenario 4 - four primitives forming a non-convex pocket across the path (a low bar, two posts and a ball above the window).
episode_s: 10.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../../scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.34, 0.0, 0.22], p1_m: [0.80, 0.0, 0.22], radius_m: 0.04}
    - {p0_m: [0.32, 0.0, 0.0], p1_m: [0.32, 0.0, 0.52], radius_m: 0.03}
    - {p0_m: [0.82, 0.0, 0.0], p1_m: [0.82, 0.0, 0.52], radius_m: 0.03}
  spheres:
    - {center_m: [0.62, 0.0, 0.95], radius_m: 0.05}
