name: s9_forearm_comes_down
description: Moving obstacle - as the arm slows at its goal, a forearm comes down onto that spot at 0.9 m/s (1.3-2.0 s), rests there for a second and lifts away; the arm has to get out of its way, then finish.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 1.3, p0_m: [0.85, -0.35, 0.93], p1_m: [0.45, -0.35, 0.91]}
      - {t_s: 2.0, p0_m: [0.85, -0.35, 0.30], p1_m: [0.45, -0.35, 0.28]}
      - {t_s: 3.0, p0_m: [0.85, -0.35, 0.30], p1_m: [0.45, -0.35, 0.28]}
      - {t_s: 3.6, p0_m: [0.85, -0.35, 0.93], p1_m: [0.45, -0.35, 0.91]}
