# The pick-and-place cell of tools/demo for the Panda (planner/robots/panda): world frame, robot
# base at the origin, table top z = 0. cosmik-pick-place sends the goals in order; cosmik-human
# places the person with person_shift_m.
tcp_wxyz: [0.0, 1.0, 0.0, 0.0]  # the goals' TCP orientation: pointing down
goals:                          # TCP positions [m]: bin A, bin B, bin A
  - {p_m: [0.45, 0.35, 0.25]}
  - {p_m: [0.45, -0.35, 0.25]}
  - {p_m: [0.45, 0.35, 0.25]}
# cosmik-human's scripts are written for bins at (0.45, +-0.35, 0.25), the person across the
# table at x 1.05-1.2 facing -x; the whole person moves by this. [m]
person_shift_m: [0.0, 0.0, 0.0]
