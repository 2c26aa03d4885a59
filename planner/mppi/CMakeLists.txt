add_library(cosmik_mppi STATIC
  clearance_probe.cpp
  collision_set.cpp
  contact_guard.cpp
  lane_kinematics.cpp
  mppi_config.cpp
  mppi_planner.cpp
  rollout.cpp
  scoring/cat_scorer.cpp
  scoring/vanilla_scorer.cpp
  mppi_config_yaml.cpp
  worker_pool.cpp)
target_include_directories(cosmik_mppi PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_mppi PUBLIC cosmik_model cosmik_geometry cosmik_control Eigen3::Eigen Threads::Threads
  yaml-cpp)
# The rollout kernels are float lane loops: let them vectorise without errno handling on sqrt.
target_compile_options(cosmik_mppi PRIVATE -fno-math-errno)
