name: search_forearm_drops_on_path_fast
description: Search candidate - s10 with its forearm coming down at 0.9 m/s instead of 0.6 m/s (0.5-1.2 s), rests for a second and lifts away.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../scenes/workcell.yaml]
moving_capsules:
  - name: human_forearm
    radius_m: 0.05
    keyframes:
      - {t_s: 0.5, p0_m: [0.85, 0.0, 0.93], p1_m: [0.45, 0.0, 0.91]}
      - {t_s: 1.2, p0_m: [0.85, 0.0, 0.30], p1_m: [0.45, 0.0, 0.28]}
      - {t_s: 2.2, p0_m: [0.85, 0.0, 0.30], p1_m: [0.45, 0.0, 0.28]}
      - {t_s: 2.8, p0_m: [0.85, 0.0, 0.93], p1_m: [0.45, 0.0, 0.91]}
