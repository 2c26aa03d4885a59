# The code the daemon's 1 kHz SCHED_FIFO torque thread runs: mode state machine, plan
# following, limits and safety reactions over an ArmIo.
add_library(cosmik_torque_loop STATIC
  contact_detector.cpp
  feedback_plausibility.cpp
  loop_mode.cpp
  speed_separation.cpp
  torque_loop.cpp
  run_torque_loop.cpp)
target_include_directories(cosmik_torque_loop PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_torque_loop PUBLIC cosmik_control cosmik_model cosmik_geometry cosmik_rt Eigen3::Eigen)
