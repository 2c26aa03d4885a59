cosmik_add_test(daemon_inputs_test
  SOURCES input_validation_test.cpp
  LIBS cosmik_daemon)
