# s5_capsule_ring redrawn for OpenArm (mapped by ../openarm.yaml like the shipped one): OpenArm's
# hand (a capsule of radius 5.5 cm across the fingers, 10 cm long) is, mapped back, twice the
# Panda's: start and goal 0.10 m further out, the ring 0.10 m in radius (twelve posts, 2 cm): the
# hand at each clears the fence beyond the planner's margin; the gaps between posts stay too
# narrow for any link.
name: s5_capsule_ring
description: Scenario 5 - a dense ring of twelve upright capsules (a circular fence) standing across the path; its inside is a dead end.
episode_s: 10.0
start: {position_m: [0.45, 0.45, 0.25], orientation_wxyz: [0, 1, 0, 0]}
goals:
  - {position_m: [0.45, -0.45, 0.25], orientation_wxyz: [0, 1, 0, 0]}
include_scenes: [../../scenes/workcell.yaml]
scene:
  capsules:
    - {p0_m: [0.5500, 0.0000, 0.0], p1_m: [0.5500, 0.0000, 0.30], radius_m: 0.02}
    - {p0_m: [0.5366, 0.0500, 0.0], p1_m: [0.5366, 0.0500, 0.30], radius_m: 0.02}
    - {p0_m: [0.5000, 0.0866, 0.0], p1_m: [0.5000, 0.0866, 0.30], radius_m: 0.02}
    - {p0_m: [0.4500, 0.1000, 0.0], p1_m: [0.4500, 0.1000, 0.30], radius_m: 0.02}
    - {p0_m: [0.4000, 0.0866, 0.0], p1_m: [0.4000, 0.0866, 0.30], radius_m: 0.02}
    - {p0_m: [0.3634, 0.0500, 0.0], p1_m: [0.3634, 0.0500, 0.30], radius_m: 0.02}
    - {p0_m: [0.3500, 0.0000, 0.0], p1_m: [0.3500, 0.0000, 0.30], radius_m: 0.02}
    - {p0_m: [0.3634, -0.0500, 0.0], p1_m: [0.3634, -0.0500, 0.30], radius_m: 0.02}
    - {p0_m: [0.4000, -0.0866, 0.0], p1_m: [0.4000, -0.0866, 0.30], radius_m: 0.02}
    - {p0_m: [0.4500, -0.1000, 0.0], p1_m: [0.4500, -0.1000, 0.30], radius_m: 0.02}
    - {p0_m: [0.5000, -0.0866, 0.0], p1_m: [0.5000, -0.0866, 0.30], radius_m: 0.02}
    - {p0_m: [0.5366, -0.0500, 0.0], p1_m: [0.5366, -0.0500, 0.30], radius_m: 0.02}
