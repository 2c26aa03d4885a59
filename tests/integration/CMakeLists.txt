# Integration tests across processes: the torque loop in this process against cosmik-simarm in
# a child process over the UDP loopback CAN fallback.
cosmik_add_test(torque_loop_simarm_test SERIAL
  SOURCES torque_loop_simarm_test.cpp
  LIBS cosmik_torque_loop cosmik_arm cosmik_model cosmik_rt cosmik_test_child_process cosmik_test_host_stall cosmik_test_steal_recorder Threads::Threads)
target_compile_definitions(torque_loop_simarm_test PRIVATE COSMIK_SIMARM_BIN="$<TARGET_FILE:cosmik-simarm>")
add_dependencies(torque_loop_simarm_test cosmik-simarm)

# cosmikd + cosmik-simarm + cosmik-human as processes, LCM inside a private network namespace.
cosmik_add_test(cosmikd_netns_test SERIAL
  SOURCES cosmikd_netns_test.cpp cosmikd_stack.cpp
  LIBS cosmik_lcmtypes cosmik_test_child_process cosmik_test_operator_key cosmik_test_private_netns cosmik_test_steal_recorder nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(cosmikd_netns_test PRIVATE COSMIK_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(cosmikd_netns_test cosmikd cosmik-simarm cosmik-human cosmik-pick-place)

# cosmikd refusing to start: bad configuration, missing bus, silent motors.
cosmik_add_test(cosmikd_startup_test
  SOURCES cosmikd_startup_test.cpp
  LIBS cosmik_test_child_process cosmik_test_operator_key cosmik_test_private_netns)
target_compile_definitions(cosmikd_startup_test PRIVATE COSMIK_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(cosmikd_startup_test cosmikd)

# The fault-injection matrix: one test per fault, each against the whole stack.
cosmik_add_test(cosmikd_fault_matrix_test SERIAL
  SOURCES cosmikd_fault_matrix_test.cpp fault_row.cpp cosmikd_stack.cpp
  LIBS cosmik_daemon cosmik_lcmtypes cosmik_model cosmik_test_child_process cosmik_test_cpu_staller cosmik_test_host_stall cosmik_test_operator_key cosmik_test_private_netns cosmik_test_steal_recorder nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(cosmikd_fault_matrix_test PRIVATE COSMIK_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(cosmikd_fault_matrix_test cosmikd cosmik-simarm cosmik-human cosmik-pick-place)

# The trust boundary: a robot PC and a LAN host in two network namespaces on a veth pair.
cosmik_add_test(cosmikd_trust_boundary_test SERIAL
  SOURCES cosmikd_trust_boundary_test.cpp cosmikd_stack.cpp
  LIBS cosmik_lcmtypes cosmik_test_child_process cosmik_test_operator_key cosmik_test_private_netns cosmik_test_steal_recorder nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(cosmikd_trust_boundary_test PRIVATE COSMIK_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(cosmikd_trust_boundary_test cosmikd cosmik-simarm cosmik-human cosmik-cli)

# cosmik-viz beside the stack in a private network namespace; the page checked in headless chromium.
cosmik_add_test(viewer_netns_test SERIAL
  SOURCES viewer_netns_test.cpp cosmikd_stack.cpp
  LIBS cosmik_daemon cosmik_lcmtypes cosmik_test_child_process cosmik_test_operator_key cosmik_test_private_netns cosmik_test_steal_recorder nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(viewer_netns_test PRIVATE COSMIK_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  COSMIK_VIZ_NODE_MODULES="${COSMIK_VIZ_NODE_MODULES}" COSMIK_VIEWER_DEFAULT_OUT="${CMAKE_BINARY_DIR}/viewer-check")
add_dependencies(viewer_netns_test cosmikd cosmik-simarm cosmik-human cosmik-viz)

# The paper's experiment (b) as tools/experiments runs it (about 15 s): the stack in a private
# network namespace, a 40 N push on the arm mid-transfer; it must give way, go on and reach its
# goal without touching the person (exit 77, skipped: no network namespace).
add_test(NAME experiment_push_and_recover
  COMMAND ${CMAKE_SOURCE_DIR}/tools/experiments --only b --out ${CMAKE_CURRENT_BINARY_DIR}/experiments)
set_tests_properties(experiment_push_and_recover PROPERTIES RUN_SERIAL TRUE TIMEOUT 120 SKIP_RETURN_CODE 77
  ENVIRONMENT "COSMIK_BUILD_DIR=${CMAKE_BINARY_DIR};COSMIK_DEMO_BUILT=1")
cosmik_test_needs(cosmikd cosmik-simarm cosmik-human cosmik-pick-place)
