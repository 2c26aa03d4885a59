# The work cell every shipped scenario stands in (`include_scenes: [scenes/workcell.yaml]`): the
# table the robot is mounted on and the two boxes the pick-and-place goes between, five capsules
# as in the paper's scene. The paper gives no dimensions; these are ours. World frame (robot base
# at the origin, table top at z = 0), metres; the daemon's static-scene format.
capsules:
  # The table top in front of the robot: three capsules along y whose tops lie in z = 0. The
  # table does not reach under the base: the base's capsule (link1) goes down to z = -0.06.
  - {p0_m: [0.35, -0.70, -0.10], p1_m: [0.35, 0.70, -0.10], radius_m: 0.10}
  - {p0_m: [0.60, -0.70, -0.10], p1_m: [0.60, 0.70, -0.10], radius_m: 0.10}
  - {p0_m: [0.85, -0.70, -0.10], p1_m: [0.85, 0.70, -0.10], radius_m: 0.10}
  # The boxes under the pick (bin A) and the place (bin B), low trays with tops at z = 0.06: 17 cm
  # below the hand when the TCP is at a goal (z = 0.25), room for the hand to duck under a forearm
  # that comes down onto it there (s9) and still stay beyond the planner's 5 cm margin.
  - {p0_m: [0.38, 0.35, 0.01], p1_m: [0.52, 0.35, 0.01], radius_m: 0.05}
  - {p0_m: [0.38, -0.35, 0.01], p1_m: [0.52, -0.35, 0.01], radius_m: 0.05}
