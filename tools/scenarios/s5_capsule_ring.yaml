name: s5_capsule_ring
description: Scenario 5 - a dense ring of twelve upright capsules (a circular fence) standing across the path; its inside is a dead end.
episode_s: 10.0
start: {position_m: [0.45, 0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.35, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.6000, 0.0000, 0.0], p1_m: [0.6000, 0.0000, 0.30], radius_m: 0.025}
    - {p0_m: [0.5799, 0.0750, 0.0], p1_m: [0.5799, 0.0750, 0.30], radius_m: 0.025}
    - {p0_m: [0.5250, 0.1299, 0.0], p1_m: [0.5250, 0.1299, 0.30], radius_m: 0.025}
    - {p0_m: [0.4500, 0.1500, 0.0], p1_m: [0.4500, 0.1500, 0.30], radius_m: 0.025}
    - {p0_m: [0.3750, 0.1299, 0.0], p1_m: [0.3750, 0.1299, 0.30], radius_m: 0.025}
    - {p0_m: [0.3201, 0.0750, 0.0], p1_m: [0.3201, 0.0750, 0.30], radius_m: 0.025}
    - {p0_m: [0.3000, 0.0000, 0.0], p1_m: [0.3000, 0.0000, 0.30], radius_m: 0.025}
    - {p0_m: [0.3201, -0.0750, 0.0], p1_m: [0.3201, -0.0750, 0.30], radius_m: 0.025}
    - {p0_m: [0.3750, -0.1299, 0.0], p1_m: [0.3750, -0.1299, 0.30], radius_m: 0.025}
    - {p0_m: [0.4500, -0.1500, 0.0], p1_m: [0.4500, -0.1500, 0.30], radius_m: 0.025}
    - {p0_m: [0.5250, -0.1299, 0.0], p1_m: [0.5250, -0.1299, 0.30], radius_m: 0.025}
    - {p0_m: [0.5799, -0.0750, 0.0], p1_m: [0.5799, -0.0750, 0.30], radius_m: 0.025}
