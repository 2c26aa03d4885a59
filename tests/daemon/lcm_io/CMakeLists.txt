cosmik_add_test(daemon_lcm_io_test
  SOURCES lcm_input_filter_test.cpp
  LIBS cosmik_daemon cosmik_test_private_netns)
