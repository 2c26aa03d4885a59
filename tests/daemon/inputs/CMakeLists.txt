cosmik_add_test(daemon_inputs_test
  SOURCES input_validation_test.cpp keypoint_capsules_test.cpp operator_gate_test.cpp human_sources_test.cpp
  LIBS cosmik_daemon)
