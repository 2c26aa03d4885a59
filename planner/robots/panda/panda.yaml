# Franka Emika Panda with hand (fingers folded into the hand body), for the planner and controller.
# Numbers from the project's Panda parameter sheet; see panda.urdf for the rigid-body model.
urdf: panda.urdf
base_link: panda_link0
tip_link: panda_hand_tcp
tcp_frame: panda_hand_tcp

# libfranka rate_limiting.h (0.9.2) qdd_max, joints 1..7. URDF has no field for these.
acceleration_limits_rad_s2: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]

# The ready pose (0, -pi/4, 0, -3pi/4, 0, pi/2, pi/4): the benchmark's IK seed.
ready_pose_rad: [0.0, -0.785398163397448, 0.0, -2.356194490192345, 0.0, 1.570796326794897, 0.785398163397448]

# Franka's joint-impedance example gains, scaled to what the simulated joints (link inertia plus
# armature) keep stable under explicit 1 kHz feedback.
follower_gains:
  kp_Nm_rad: [600, 600, 600, 600, 250, 150, 50]
  kd_Nms_rad: [50, 50, 50, 50, 30, 25, 15]

# Franka's self-collision capsules (franka_description, link_with_sc) without the link0 one,
# endpoints in the named link frame, base radii (franka_robot.xacro adds 0.03 on top; the planner
# adds its own margin instead). link7b is given in the link7_sc frame (yaw +pi/4) in the xacro and
# rotated into link7 here; the hand capsules are kept in the hand frame where they are defined.
capsules:
  - {name: link1,  link: panda_link1, p0: [0.0, 0.0, -0.333], p1: [0.0, 0.0, -0.05], radius: 0.06}
  - {name: link2,  link: panda_link2, p0: [0.0, 0.0, -0.06],  p1: [0.0, 0.0, 0.06],  radius: 0.06}
  - {name: link3,  link: panda_link3, p0: [0.0, 0.0, -0.22],  p1: [0.0, 0.0, -0.07], radius: 0.06}
  - {name: link4,  link: panda_link4, p0: [0.0, 0.0, -0.06],  p1: [0.0, 0.0, 0.06],  radius: 0.06}
  - {name: link5a, link: panda_link5, p0: [0.0, 0.0, -0.31],  p1: [0.0, 0.0, -0.21], radius: 0.06}
  - {name: link5b, link: panda_link5, p0: [0.0, 0.08, -0.20], p1: [0.0, 0.08, -0.06], radius: 0.025}
  - {name: link6,  link: panda_link6, p0: [0.0, 0.0, -0.07],  p1: [0.0, 0.0, 0.01],  radius: 0.05}
  - {name: link7a, link: panda_link7, p0: [0.0, 0.0, -0.06],  p1: [0.0, 0.0, 0.08],  radius: 0.04}
  - {name: link7b, link: panda_link7, p0: [0.0388908730, 0.0388908730, 0.082], p1: [0.0459619408, 0.0459619408, 0.082], radius: 0.03}
  - {name: hand_a, link: panda_hand,  p0: [0.0, -0.05, 0.04], p1: [0.0, 0.05, 0.04], radius: 0.04}
  - {name: hand_b, link: panda_hand,  p0: [0.0, -0.05, 0.10], p1: [0.0, 0.05, 0.10], radius: 0.02}

# Pairs of capsules on non-adjacent links that the joint ranges let meet: the shoulder column
# (link1, link2) against the forearm, wrist and hand, and the upper arm (link3) against the wrist
# and hand. Left out: neighbours that always overlap around their joint (link1-link2, link2-link3,
# ...), pairs the joint ranges keep apart, and the wrist fold link5-hand, which Franka's capsules
# already close at q = 0 (q6 = 0 sits next to its lower limit): joint 6's range guards it.
# None of these is in contact at q = 0 or q_ready (tests/planner/model). The sampled analysis in
# tests/planner/model/self_pairs_test.cpp (10^6 configurations) prints every pair's least
# clearance: each listed pair comes within the planner's margin somewhere; left out but within
# it are link1-link3 (moved by q2 alone, overlapping for |q2| >= 1.29 rad), the wrist fold
# (overlapping for q6 <= 0.20 rad, inside the planner's limits) and link5a/b-link7a/b (never in
# contact).
self_collision_pairs:
  - [link1, link5a]
  - [link1, link5b]
  - [link1, link6]
  - [link1, link7a]
  - [link1, link7b]
  - [link1, hand_a]
  - [link1, hand_b]
  - [link2, link5b]
  - [link2, link6]
  - [link2, link7a]
  - [link2, link7b]
  - [link2, hand_a]
  - [link2, hand_b]
  - [link3, link7a]
  - [link3, link7b]
  - [link3, hand_a]
  - [link3, hand_b]
