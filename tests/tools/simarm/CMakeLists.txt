cosmik_add_test(simarm_test
  SOURCES sim_arm_inprocess_test.cpp encoder_faults_test.cpp push_test.cpp
  LIBS cosmik_simarm_lib cosmik_arm cosmik_model)
cosmik_add_test(simarm_loopback_test
  SOURCES sim_arm_loopback_test.cpp
  LIBS cosmik_arm cosmik_model)
target_compile_definitions(simarm_loopback_test PRIVATE COSMIK_SIMARM_BIN="$<TARGET_FILE:cosmik-simarm>")
add_dependencies(simarm_loopback_test cosmik-simarm)
