name: s4_pocket
description: Scenario 4 - four primitives forming a non-convex pocket across the path (a low bar, two posts and a ball above the window).
episode_s: 10.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.28, 0.0, 0.22], p1_m: [0.64, 0.0, 0.22], radius_m: 0.04}
    - {p0_m: [0.26, 0.0, 0.0], p1_m: [0.26, 0.0, 0.42], radius_m: 0.03}
    - {p0_m: [0.66, 0.0, 0.0], p1_m: [0.66, 0.0, 0.42], radius_m: 0.03}
  spheres:
    - {center_m: [0.56, 0.0, 0.52], radius_m: 0.05}
