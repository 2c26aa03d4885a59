cosmik_add_test(cli_test
  SOURCES cli_messages_test.cpp check_robot_test.cpp
  LIBS cosmik_cli_lib)

# Runs the real binary inside a private network namespace.
cosmik_add_test(cli_netns_test
  SOURCES cli_netns_test.cpp
  LIBS cosmik_lcmtypes cosmik_test_child_process cosmik_test_operator_key cosmik_test_private_netns)
target_compile_definitions(cli_netns_test PRIVATE COSMIK_CLI_BIN="$<TARGET_FILE:cosmik-cli>")
add_dependencies(cli_netns_test cosmik-cli)
