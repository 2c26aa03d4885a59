# s7_arm_rests_on_path as shipped, marked a negative control for OpenArm: the forearm rests for
# good on the path, and mapped into OpenArm's workspace (../openarm.yaml) it rests 2.2 cm from
# OpenArm's hand at the goal (twice the Panda's, mapped back). The daemon grows a resting person by
# how far they can have moved since the frame's capture (speed bound x frame age, up to 7 cm in the
# benchmark), so the planner's 5 cm margin keeps the arm 12 cm from it and the goal cannot be held.
# Redrawn to clear the goal by that much (the rest moved towards the start), the forearm lands on
# the arm as it leaves (10 of 10 trials touched; 3 of 5 with it arriving at 0.8 s): at half the
# Panda's size the drawings tried found no room on the path for both. What counts here, as in
# the other negative controls, is that the arm never touches.
name: s7_arm_rests_on_path
description: Negative control on OpenArm - a human forearm swings in across the path (0-0.3 s), blocks it, then lowers and rests on it (0.3-1.5 s), too near OpenArm's goal for the arm to hold it.
expect_infeasible: true
episode_s: 10.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../../scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 0.0, p0_m: [0.90, -0.05, 0.45], p1_m: [1.20, -0.05, 0.50]}
      - {t_s: 0.3, p0_m: [0.35, -0.05, 0.33], p1_m: [0.65, -0.05, 0.36]}
      - {t_s: 1.5, p0_m: [0.35, -0.05, 0.24], p1_m: [0.65, -0.05, 0.25]}
