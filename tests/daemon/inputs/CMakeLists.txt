cosmik_add_test(daemon_inputs_test
  SOURCES input_validation_test.cpp keypoint_capsules_test.cpp
  LIBS cosmik_daemon)
