# cosmik-cli: goals, mode commands and the status view over LCM.
add_library(cosmik_cli_lib STATIC
  cli_messages.cpp
  status_view.cpp
  goal_waiter.cpp
  check_robot.cpp)
target_include_directories(cosmik_cli_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_cli_lib PUBLIC cosmik_lcmtypes cosmik_operator_mac cosmik_arm cosmik_model cosmik_geometry cosmik_mppi)

add_executable(cosmik-cli main.cpp)
target_link_libraries(cosmik-cli PRIVATE cosmik_cli_lib CLI11::CLI11)
