# cosmik-pick-place: the demo's goal sequence and observer.
add_library(cosmik_pick_place_lib STATIC cell.cpp pick_place_run.cpp)
target_include_directories(cosmik_pick_place_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_pick_place_lib PUBLIC cosmik_mppi cosmik_model cosmik_yaml_map cosmik_lcmtypes cosmik_operator_mac)

add_executable(cosmik-pick-place main.cpp)
target_link_libraries(cosmik-pick-place PRIVATE cosmik_pick_place_lib CLI11::CLI11 nlohmann_json::nlohmann_json)
