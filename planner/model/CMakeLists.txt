# Robot model, URDF loading, kinematics and dynamics.
add_library(cosmik_model STATIC
  data_dir.cpp
  urdf_loader.cpp
  robot_description.cpp
  collision_hulls.cpp
  capsule_coverage.cpp
  kinematics.cpp
  dynamics.cpp)
target_include_directories(cosmik_model PUBLIC ${CMAKE_SOURCE_DIR})
# planner/geometry is added after this folder; the generator expression is resolved once all
# targets exist (the primitives, and the point-segment distance of the capsule coverage).
target_link_libraries(cosmik_model
  PUBLIC Eigen3::Eigen $<TARGET_NAME_IF_EXISTS:cosmik_geometry>
  PRIVATE urdfdom::urdfdom_model cosmik_yaml_map)
target_compile_definitions(cosmik_model PRIVATE COSMIK_SOURCE_DATA_DIR="${COSMIK_SOURCE_DATA_DIR}")
