# The reader of every YAML config file (yaml_map.hpp); yaml-cpp stays inside it.
add_library(cosmik_yaml_map STATIC yaml_map.cpp)
target_include_directories(cosmik_yaml_map PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_yaml_map PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
