# libFuzzer targets of the input decoders: LCM messages, CAN replies and frames, the YAML loaders.
# Built only with COSMIK_FUZZ=ON under clang (tests/fuzz/run-fuzzers configures such a tree); the
# top-level CMakeLists.txt then compiles every project source with ASan, UBSan and fuzzer
# coverage. Seeds: corpus/<target>/. One target per file.

set(COSMIK_FUZZ_TARGETS "")

# cosmik_add_fuzzer(NAME LIBS lib...): NAME.cpp linked with libFuzzer's main.
function(cosmik_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${name} PRIVATE COSMIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(COSMIK_FUZZ_TARGETS ${COSMIK_FUZZ_TARGETS} ${name} PARENT_SCOPE)
endfunction()

cosmik_add_fuzzer(fuzz_lcm_decode LIBS cosmik_lcmtypes)
cosmik_add_fuzzer(fuzz_mit_reply LIBS cosmik_motor)
cosmik_add_fuzzer(fuzz_loopback_datagram LIBS cosmik_can)
cosmik_add_fuzzer(fuzz_can_frames LIBS cosmik_can)
cosmik_add_fuzzer(fuzz_arm_driver_config LIBS cosmik_arm)
cosmik_add_fuzzer(fuzz_mppi_config_yaml LIBS cosmik_mppi)
cosmik_add_fuzzer(fuzz_robot_description LIBS cosmik_model yaml-cpp)
cosmik_add_fuzzer(fuzz_scenario LIBS cosmik_bench_lib)

# ---- The daemon: its configuration (cosmikd --config) and its LCM input checks ----------------
cosmik_add_fuzzer(fuzz_daemon_config LIBS cosmik_daemon)
cosmik_add_fuzzer(fuzz_daemon_inputs LIBS cosmik_daemon)
# Seeds of fuzz_daemon_inputs, stamped for its receive time (run-fuzzers refreshes them every run).
add_executable(make_daemon_input_seeds make_daemon_input_seeds.cpp)
target_link_libraries(make_daemon_input_seeds PRIVATE cosmik_daemon)
# -----------------------------------------------------------------------------------------------

# Seeds of fuzz_lcm_decode from the generated types (run-fuzzers refreshes them every run).
add_executable(make_lcm_seeds make_lcm_seeds.cpp)
target_link_libraries(make_lcm_seeds PRIVATE cosmik_lcmtypes)

add_custom_target(cosmik_fuzzers DEPENDS ${COSMIK_FUZZ_TARGETS} make_lcm_seeds make_daemon_input_seeds)
# The list run-fuzzers iterates over, one target name per line.
list(JOIN COSMIK_FUZZ_TARGETS "\n" _fuzz_target_lines)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/fuzz_targets.txt "${_fuzz_target_lines}\n")
