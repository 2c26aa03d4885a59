cosmik_add_test(sim_test
  SOURCES mujoco_arm_test.cpp
  LIBS cosmik_sim cosmik_model mujoco::mujoco cosmik_test_allocation_counter)
cosmik_add_test(openarm_plant_test
  SOURCES openarm_plant_test.cpp
  LIBS cosmik_sim cosmik_model mujoco::mujoco urdfdom::urdfdom_model)
