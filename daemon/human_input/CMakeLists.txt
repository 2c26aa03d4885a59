# Human input of the daemon: validated keypoint frames and the body model that turns them into
# capsules (runs in the LCM thread).
add_library(cosmik_body_model STATIC
  keypoint_names.cpp
  body_part.cpp
  body_model.cpp
  body_model_yaml.cpp
  keypoint_frame.cpp
  capsule_builder.cpp)
target_include_directories(cosmik_body_model PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_body_model PUBLIC cosmik_lcmtypes cosmik_yaml_map Eigen3::Eigen)
