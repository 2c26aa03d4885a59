cosmik_add_test(human_tool_test
  SOURCES scripts_test.cpp frame_source_test.cpp recording_test.cpp
  LIBS cosmik_human_lib cosmik_geometry)

# Runs the real binary inside a private network namespace.
cosmik_add_test(human_netns_test
  SOURCES human_netns_test.cpp
  LIBS cosmik_lcmtypes cosmik_test_child_process cosmik_test_private_netns)
target_compile_definitions(human_netns_test PRIVATE COSMIK_HUMAN_BIN="$<TARGET_FILE:cosmik-human>")
add_dependencies(human_netns_test cosmik-human)
