name: search_forearm_comes_down_fast
description: Search candidate - s9's forearm coming down onto the goal at 1.3 m/s (1.3-1.8 s) instead of 0.9 m/s, resting there for a second and lifting away.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 1.3, p0_m: [0.85, -0.35, 0.93], p1_m: [0.45, -0.35, 0.91]}
      - {t_s: 1.8, p0_m: [0.85, -0.35, 0.30], p1_m: [0.45, -0.35, 0.28]}
      - {t_s: 2.8, p0_m: [0.85, -0.35, 0.30], p1_m: [0.45, -0.35, 0.28]}
      - {t_s: 3.4, p0_m: [0.85, -0.35, 0.93], p1_m: [0.45, -0.35, 0.91]}
