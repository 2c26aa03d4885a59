cosmik_add_test(arm_driver_test
  SOURCES bus_load_test.cpp config_test.cpp joint_motor_fit_test.cpp master_filter_test.cpp arm_driver_test.cpp
  LIBS cosmik_arm cosmik_simarm_lib cosmik_model)
cosmik_add_test(arm_driver_alloc_test
  SOURCES arm_driver_alloc_test.cpp
  LIBS cosmik_arm cosmik_simarm_lib cosmik_test_allocation_counter)
