add_library(cosmik_mppi STATIC
  clearance_probe.cpp
  collision_set.cpp
  contact_guard.cpp
  control_filter.cpp
  lane_kinematics.cpp
  mppi_config.cpp
  mppi_planner.cpp
  person_draws.cpp
  rollout.cpp
  scoring/cat_scorer.cpp
  scoring/vanilla_scorer.cpp
  mppi_config_yaml.cpp
  scene_yaml.cpp
  worker_pool.cpp)
target_include_directories(cosmik_mppi PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_mppi PUBLIC cosmik_model cosmik_geometry cosmik_control cosmik_yaml_map Eigen3::Eigen
  Threads::Threads)
# The rollout kernels are float lane loops: let them vectorise without errno handling on sqrt.
target_compile_options(cosmik_mppi PRIVATE -fno-math-errno)
# An AVX-512 clone of the hot path beside the -march one (kernel_targets.hpp); only where the
# build targets x86-64-v3 and the compiler is GCC, and not in the sanitizer tree.
option(COSMIK_MULTIVERSION "Also build the rollout kernels for x86-64-v4, chosen at run time" ON)
if(COSMIK_MULTIVERSION AND COSMIK_ARCH STREQUAL "x86-64-v3" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
   AND NOT COSMIK_SANITIZE)
  target_compile_definitions(cosmik_mppi PRIVATE COSMIK_MULTIVERSION_KERNELS)
endif()
