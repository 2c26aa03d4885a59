cosmik_add_test(mppi_test
  SOURCES
    cat_scorer_test.cpp
    control_filter_test.cpp
    collision_set_test.cpp
    contact_guard_test.cpp
    critics_test.cpp
    gaussian_lanes_test.cpp
    goal_pose_cost_test.cpp
    lane_kinematics_test.cpp
    lane_math_test.cpp
    mppi_config_yaml_test.cpp
    mppi_planner_test.cpp
    people_speed_cap_test.cpp
    person_draws_test.cpp
    quadratic_convergence_test.cpp
    rollout_test.cpp
    sampling_noise_test.cpp
    vanilla_scorer_test.cpp
    worker_pool_test.cpp
  LIBS cosmik_mppi cosmik_model cosmik_geometry fcl)

# Its own binary: the counting operator new replaces the global one in it.
cosmik_add_test(planning_step_alloc_test
  SOURCES planning_step_alloc_test.cpp
  LIBS cosmik_mppi cosmik_test_allocation_counter)

# Not a ctest: the contact guard's cost per planning step.
find_package(benchmark REQUIRED)
add_executable(bench_contact_guard bench_contact_guard.cpp)
target_link_libraries(bench_contact_guard PRIVATE cosmik_mppi benchmark::benchmark)

# Not a ctest: what drawing the person from their uncertainty costs per step.
add_executable(bench_person_draws bench_person_draws.cpp)
target_link_libraries(bench_person_draws PRIVATE cosmik_mppi benchmark::benchmark)
