# The pick-and-place cell of tools/demo for OpenArm (planner/robots/openarm): world frame, robot
# base at the origin, table top z = 0. OpenArm reaches about 0.6 m from its shoulder (0.12 m
# above the base); its wrist (joint 6 +-0.79 rad) cannot hold the TCP straight down on both
# sides, so each bin is approached as the arm's own pose there has it: q = (-+0.42, +-0.66,
# +-0.57, 1.47, +-0.59, -+0.54, 1.09) rad, 0.25 rad or more from every joint limit, the TCP tilted
# 18 degrees from straight down. Positions and orientations are those poses' TCP (the URDF's
# kinematics).
goals:                          # bin A, bin B, bin A
  - {p_m: [0.290, 0.192, 0.070], wxyz: [0.1077, -0.2944, 0.9428, 0.1139]}
  - {p_m: [0.285, -0.199, 0.072], wxyz: [0.1077, 0.2944, 0.9428, -0.1139]}
  - {p_m: [0.290, 0.192, 0.070], wxyz: [0.1077, -0.2944, 0.9428, 0.1139]}
# The scripts' person, written for bins at (0.45, +-0.35, 0.25), moved by the shift of the
# bins' midpoint: 0.16 m nearer the base and 0.18 m lower (a person at a lower table). [m]
person_shift_m: [-0.16, 0.0, -0.18]
