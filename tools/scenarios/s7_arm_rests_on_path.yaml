name: s7_arm_rests_on_path
description: Moving obstacle - a human forearm swings in across the path (0-0.3 s), blocks it, then lowers and rests on it (0.3-1.5 s).
episode_s: 10.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 0.0, p0_m: [0.90, -0.05, 0.45], p1_m: [1.20, -0.05, 0.50]}
      - {t_s: 0.3, p0_m: [0.35, -0.05, 0.33], p1_m: [0.65, -0.05, 0.36]}
      - {t_s: 1.5, p0_m: [0.35, -0.05, 0.24], p1_m: [0.65, -0.05, 0.25]}
