add_subdirectory(torque_loop)
add_subdirectory(human_input)

find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

# Everything of cosmikd but main(): tests build daemons from it.
add_library(cosmik_daemon STATIC
  config/daemon_config.cpp
  inputs/human_sources.cpp
  inputs/input_validation.cpp
  inputs/keypoint_capsules.cpp
  inputs/operator_gate.cpp
  lcm_io/black_box.cpp
  lcm_io/black_box_cycle.cpp
  lcm_io/latency_window.cpp
  lcm_io/lcm_bridge.cpp
  lcm_io/lcm_input_filter.cpp
  lcm_io/operator_command.cpp
  lcm_io/status_codes.cpp
  log/log.cpp
  planner_loop/human_prediction.cpp
  planner_loop/mppi_joint_planner.cpp
  planner_loop/planner_loop.cpp
  planner_loop/rollout_sampler.cpp
  planner_loop/sample_budget.cpp
  supervisor/cosmikd.cpp
  supervisor/last_pose.cpp
  supervisor/last_pose_keeper.cpp
  supervisor/planner_thread.cpp
  supervisor/pose_tap.cpp
  supervisor/systemd_notify.cpp
  supervisor/torque_thread.cpp)
target_include_directories(cosmik_daemon PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_daemon PUBLIC cosmik_torque_loop cosmik_body_model cosmik_mppi cosmik_arm cosmik_plant_yaml cosmik_lcmtypes
  cosmik_operator_mac cosmik_rt cosmik_yaml_map Threads::Threads PkgConfig::SYSTEMD)

add_executable(cosmikd main/main.cpp)
target_link_libraries(cosmikd PRIVATE cosmik_daemon CLI11::CLI11)
target_compile_definitions(cosmikd PRIVATE COSMIK_VERSION="${PROJECT_VERSION}")
