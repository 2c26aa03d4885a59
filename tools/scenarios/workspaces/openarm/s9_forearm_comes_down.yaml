# s9_forearm_comes_down redrawn for OpenArm (mapped by ../openarm.yaml like the shipped one): the
# forearm lifts on to z 1.60 (shipped: 0.93) at the same speed, and rests there. Mapped as shipped,
# its last rest is 6.2 cm from OpenArm's elbow-up arm at the goal, within the planner's margin plus
# how far a resting person is grown (speed bound x frame age, 7 cm in the benchmark, and OpenArm's
# rest growth, 0.3 m/s from the capture to 0.3 s past now, 11 cm), so the goal could not be held.
name: s9_forearm_comes_down
description: Moving obstacle - as the arm slows at its goal, a forearm comes down onto that spot at 0.9 m/s (1.3-2.0 s), rests there for a second and lifts away, clear of OpenArm's elbow at the goal.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../../scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 1.3, p0_m: [0.85, -0.35, 0.93], p1_m: [0.45, -0.35, 0.91]}
      - {t_s: 2.0, p0_m: [0.85, -0.35, 0.30], p1_m: [0.45, -0.35, 0.28]}
      - {t_s: 3.0, p0_m: [0.85, -0.35, 0.30], p1_m: [0.45, -0.35, 0.28]}
      - {t_s: 4.25, p0_m: [0.85, -0.35, 1.60], p1_m: [0.45, -0.35, 1.58]}
