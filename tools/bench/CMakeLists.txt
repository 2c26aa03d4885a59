add_library(cosmik_bench_lib STATIC
  episode.cpp
  estimator_feed.cpp
  gbmpc_joint_planner.cpp
  inverse_kinematics.cpp
  paper_report.cpp
  planner_timing.cpp
  report.cpp
  scenario.cpp
  straight_line.cpp
  sweep.cpp
  workspace_map.cpp)
target_include_directories(cosmik_bench_lib PUBLIC ${CMAKE_SOURCE_DIR})
# cosmik_daemon: the planner sees moving people through the daemon's own motion fit.
target_link_libraries(cosmik_bench_lib PUBLIC cosmik_daemon cosmik_gbmpc cosmik_mppi cosmik_control cosmik_model cosmik_geometry cosmik_sim
  cosmik_yaml_map nlohmann_json::nlohmann_json)

add_executable(cosmik-bench main.cpp)
target_link_libraries(cosmik-bench PRIVATE cosmik_bench_lib CLI11::CLI11)

# --trajectory DIR --html: each trial as a self-contained page of cosmik-viz (tools/viz).
target_sources(cosmik-bench PRIVATE trajectory_html.cpp)
target_link_libraries(cosmik-bench PRIVATE cosmik_viz_lib)
add_dependencies(cosmik-bench cosmik_viz_web)
