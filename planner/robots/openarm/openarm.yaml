# OpenArm v1.0, one arm with its parallel gripper (fingers folded into the hand), for the planner
# and controller. See openarm.urdf for the rigid-body model and where it comes from.
urdf: openarm.urdf
base_link: openarm_link0
tip_link: openarm_hand_tcp
tcp_frame: openarm_hand_tcp

# The URDF has no field for these. Chosen for work next to people: the links are light and the
# motors strong, so these are the planner's choice, not the motors' limits.
acceleration_limits_rad_s2: [10.0, 10.0, 10.0, 10.0, 15.0, 15.0, 15.0]
# The URDF's velocities are the motors' (16.8, 5.4, 20.9 rad/s); the arm works at these.
velocity_limits_rad_s: [2.5, 2.5, 2.5, 2.5, 3.0, 3.0, 3.0]

# Elbow up, the hand pointing down in front of the base, 60 degrees round from x (the middle of
# joint 1's range): the benchmark's IK seed.
ready_pose_rad: [1.0, 0.0, 0.08, 1.65, 0.0, 0.05, 1.09]

# PD gains of the torque loop at 1 kHz: about 2 sqrt(kp I) damping for the link inertias (plus
# the motors' rotor inertia), a quarter of the Panda's stiffness for a third of its effort.
follower_gains:
  kp_Nm_rad: [150, 150, 100, 100, 30, 30, 30]
  kd_Nms_rad: [5, 5, 3, 3, 0.8, 0.8, 0.8]

collision_hulls: openarm_hulls.yaml

# One capsule per link, fitted by cosmik-fit-capsules (planner/robots/README.md) to the
# description's collision meshes (collision_meshes.yaml): the least-volume capsule found that
# contains every mesh vertex, checked with FCL; the hand's holds both fingers closed and open.
# Link frames, metres. openarm_hulls.yaml keeps the meshes' hull points for check-robot.
capsules:
  - {name: link0, link: openarm_link0, p0: [0.0000, -0.0198, 0.0312], p1: [0.0000, 0.0199, 0.0313], radius: 0.0585}
  - {name: link1, link: openarm_link1, p0: [0.0001, 0.0000, 0.0317], p1: [0.0072, 0.0000, 0.0617], radius: 0.0565}
  - {name: link2, link: openarm_link2, p0: [-0.0026, 0.0002, -0.0010], p1: [0.0233, -0.0017, 0.0410], radius: 0.0495}
  - {name: link3, link: openarm_link3, p0: [-0.0030, 0.0000, 0.1561], p1: [-0.0041, -0.0002, 0.0253], radius: 0.0455}
  - {name: link4, link: openarm_link4, p0: [-0.0030, -0.0315, 0.0001], p1: [-0.0028, -0.0315, 0.0667], radius: 0.0505}
  - {name: link5, link: openarm_link5, p0: [0.0000, 0.0000, 0.0322], p1: [0.0000, 0.0000, 0.1029], radius: 0.0455}
  - {name: link6, link: openarm_link6, p0: [-0.0375, -0.0092, 0.0000], p1: [-0.0375, 0.0094, 0.0000], radius: 0.0380}
  - {name: link7, link: openarm_link7, p0: [0.0000, 0.0000, 0.0780], p1: [0.0000, 0.0093, 0.0038], radius: 0.0330}
  - {name: hand,  link: openarm_hand,  p0: [-0.0001, -0.0460, 0.0409], p1: [0.0001, 0.0578, 0.0409], radius: 0.0550}

# Self pairs violate from 2.5 cm on (people's, the planner's margin, from 5 cm): the upper arm and
# the forearm (link3, link5) lie 34-40 mm apart at every elbow angle up to 1.8 rad, so with the
# people's margin every plan would start in violation. Listed: the pairs on non-adjacent bodies
# that come within that margin somewhere inside the joint limits (10^5 sampled configurations,
# tests/planner/model/openarm_test.cpp prints each pair's least clearance), none within it at
# q = 0 or the ready pose: link0 against link3, link5-7 and the hand; link1 against link5-7 and
# the hand; link2 against link5, link7 and the hand; link3 against link5 and the hand. Left out:
# neighbours around a joint whose capsules always overlap (link0-link2 and link1-link3 across the
# short shoulder bodies, link5-link7 across the wrist's zero-length link6), and pairs that stay
# farther apart than the margin everywhere sampled.
self_collision_margin_m: 0.025
self_collision_pairs:
  - [link0, link3]
  - [link0, link5]
  - [link0, link6]
  - [link0, link7]
  - [link0, hand]
  - [link1, link5]
  - [link1, link6]
  - [link1, link7]
  - [link1, hand]
  - [link2, link5]
  - [link2, link7]
  - [link2, hand]
  - [link3, link5]
  - [link3, hand]
