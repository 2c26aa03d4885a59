cosmik_add_test(control_test
  SOURCES brake_plan_test.cpp plan_test.cpp plan_follower_test.cpp
  LIBS cosmik_control cosmik_model cosmik_test_allocation_counter)
