name: search_forearm_sweeps_across_fast
description: Search candidate - s8's forearm sweeping in across the path at 2 m/s instead of 1 m/s.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 0.0, p0_m: [1.05, -0.15, 0.28], p1_m: [1.05, 0.15, 0.30]}
      - {t_s: 0.35, p0_m: [0.35, -0.15, 0.28], p1_m: [0.35, 0.15, 0.30]}
      - {t_s: 0.95, p0_m: [0.55, -0.15, 0.80], p1_m: [0.55, 0.15, 0.82]}
      - {t_s: 1.45, p0_m: [1.05, -0.15, 0.80], p1_m: [1.05, 0.15, 0.82]}
