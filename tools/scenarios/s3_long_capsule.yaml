name: s3_long_capsule
description: Scenario 3 - an elongated, thicker capsule across the whole reachable width; going around its ends is no longer possible.
episode_s: 8.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.2, 0.0, 0.28], p1_m: [0.95, 0.0, 0.28], radius_m: 0.06}
