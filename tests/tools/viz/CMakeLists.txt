add_library(cosmik_test_synthetic_log STATIC synthetic_log.cpp)
target_include_directories(cosmik_test_synthetic_log PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_test_synthetic_log PUBLIC cosmik_lcmtypes)

cosmik_add_test(viz_test
  SOURCES listen_address_test.cpp timed_history_test.cpp view_frame_test.cpp log_playback_test.cpp web_server_test.cpp
  LIBS cosmik_viz_lib cosmik_mppi cosmik_test_synthetic_log)

# cosmik-viz --log as a process, its page in headless chromium (loopback HTTP, no LCM).
cosmik_add_test(viewer_log_test
  SOURCES viewer_log_test.cpp
  LIBS cosmik_test_child_process cosmik_test_synthetic_log nlohmann_json::nlohmann_json)
target_compile_definitions(viewer_log_test PRIVATE COSMIK_VIZ_BIN="$<TARGET_FILE:cosmik-viz>"
  COSMIK_VIZ_NODE_MODULES="${COSMIK_VIZ_NODE_MODULES}")
add_dependencies(viewer_log_test cosmik-viz)
cosmik_test_needs(cosmik-viz)

# cosmik-bench --trajectory DIR --html: a trial's replay opened from disk in headless chromium.
cosmik_add_test(bench_html_test
  SOURCES bench_html_test.cpp
  LIBS cosmik_model cosmik_test_child_process nlohmann_json::nlohmann_json)
target_compile_definitions(bench_html_test PRIVATE COSMIK_BENCH_BIN="$<TARGET_FILE:cosmik-bench>"
  COSMIK_VIZ_NODE_MODULES="${COSMIK_VIZ_NODE_MODULES}")
add_dependencies(bench_html_test cosmik-bench)
