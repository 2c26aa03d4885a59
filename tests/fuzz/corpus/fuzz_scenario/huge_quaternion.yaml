goals: [{position_m: [0.4, 0.1, 0.3], orientation_wxyz: [1e200, 0, 0, 0]}]
start_q_rad: [0, -0.78, 0, -2.36, 0, 1.57, 0.78]
