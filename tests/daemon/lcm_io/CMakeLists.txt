cosmik_add_test(daemon_lcm_io_test
  SOURCES lcm_input_filter_test.cpp
  LIBS cosmik_daemon cosmik_test_private_netns)

# The black box: what a fault or a contact leaves on disk, and its configuration.
cosmik_add_test(black_box_test
  SOURCES black_box_test.cpp black_box_config_test.cpp
  LIBS cosmik_daemon)

# Its zero-allocation proof replaces the global operator new, so it gets its own executable.
cosmik_add_test(black_box_alloc_test
  SOURCES black_box_alloc_test.cpp
  LIBS cosmik_daemon cosmik_test_allocation_counter)

# The tools read its files: lcm-logplayer replays one (in a private network namespace) and
# lcm-spy's type lookup decodes one (Java; skipped and said so without a JDK or the jars).
find_program(COSMIK_LCM_LOGPLAYER lcm-logplayer)
find_package(Java QUIET COMPONENTS Runtime)
cosmik_add_test(black_box_replay_test
  SOURCES black_box_replay_test.cpp black_box_spy_decode_test.cpp
  LIBS cosmik_daemon cosmik_test_child_process cosmik_test_private_netns)
target_compile_definitions(black_box_replay_test PRIVATE
  COSMIK_LCM_LOGPLAYER="$<$<BOOL:${COSMIK_LCM_LOGPLAYER}>:${COSMIK_LCM_LOGPLAYER}>"
  COSMIK_JAVA="$<$<BOOL:${Java_JAVA_EXECUTABLE}>:${Java_JAVA_EXECUTABLE}>"
  COSMIK_LCM_JAVA_JAR="${COSMIK_LCM_JAVA_JAR}"
  COSMIK_LCMTYPES_JAR="${COSMIK_LCMTYPES_JAR}")
if(TARGET cosmik_lcmtypes_jar)
  add_dependencies(black_box_replay_test cosmik_lcmtypes_jar)
endif()
