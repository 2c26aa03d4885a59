cosmik_add_test(bench_test
  SOURCES scenario_test.cpp episode_test.cpp estimator_feed_test.cpp
  LIBS cosmik_bench_lib fcl)
add_subdirectory(simarm)
add_subdirectory(human)
add_subdirectory(cli)
add_subdirectory(viz)

# cosmik-bench --sweep and --planner-only as a process (the sweep's plot needs python3-matplotlib).
# Not SERIAL: it asserts no timing, and the timing-sensitive tests (SERIAL) run alone anyway.
cosmik_add_test(bench_sweep_test
  SOURCES bench_sweep_test.cpp
  LIBS cosmik_test_child_process nlohmann_json::nlohmann_json)
target_compile_definitions(bench_sweep_test PRIVATE COSMIK_BENCH_BIN="$<TARGET_FILE:cosmik-bench>")
add_dependencies(bench_sweep_test cosmik-bench)

# cosmik-bench --report as a process (its figures need python3-matplotlib).
cosmik_add_test(bench_report_test
  SOURCES bench_report_test.cpp
  LIBS cosmik_test_child_process nlohmann_json::nlohmann_json)
target_compile_definitions(bench_report_test PRIVATE COSMIK_BENCH_BIN="$<TARGET_FILE:cosmik-bench>")
add_dependencies(bench_report_test cosmik-bench)
