name: s8_forearm_sweeps_across
description: Moving obstacle - while the arm crosses, a forearm held across its path sweeps in toward the robot at 1 m/s (0-0.7 s), then lifts away and withdraws (0.7-1.8 s); the arm has to yield and let it pass.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 0.0, p0_m: [1.05, -0.15, 0.28], p1_m: [1.05, 0.15, 0.30]}
      - {t_s: 0.7, p0_m: [0.35, -0.15, 0.28], p1_m: [0.35, 0.15, 0.30]}
      - {t_s: 1.3, p0_m: [0.55, -0.15, 0.80], p1_m: [0.55, 0.15, 0.82]}
      - {t_s: 1.8, p0_m: [1.05, -0.15, 0.80], p1_m: [1.05, 0.15, 0.82]}
