cosmik_add_test(gbmpc_test
  SOURCES
    clearance_constraints_test.cpp
    gbmpc_planner_test.cpp
  LIBS cosmik_gbmpc cosmik_model cosmik_geometry fcl)

# GB-MPC in the benchmark's closed loop (the daemon's torque and planner loops on the MuJoCo plant).
cosmik_add_test(gbmpc_episode_test
  SOURCES gbmpc_episode_test.cpp
  LIBS cosmik_bench_lib)
