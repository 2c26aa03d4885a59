add_library(cosmik_bench_lib STATIC
  episode.cpp
  inverse_kinematics.cpp
  report.cpp
  scenario.cpp
  straight_line.cpp)
target_include_directories(cosmik_bench_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_bench_lib PUBLIC cosmik_mppi cosmik_control cosmik_model cosmik_geometry cosmik_sim
  yaml-cpp nlohmann_json::nlohmann_json)

add_executable(cosmik-bench main.cpp)
target_link_libraries(cosmik-bench PRIVATE cosmik_bench_lib CLI11::CLI11)
