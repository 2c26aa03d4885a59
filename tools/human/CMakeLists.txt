# cosmik-human: scripted human motion (keypoints or body-model capsules) over LCM.
add_library(cosmik_human_lib STATIC
  skeleton.cpp
  pose_track.cpp
  scripts.cpp
  estimator_noise.cpp
  recording.cpp
  frame_source.cpp
  publisher.cpp)
target_include_directories(cosmik_human_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_human_lib PUBLIC cosmik_body_model cosmik_lcmtypes Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json)

add_executable(cosmik-human main.cpp)
target_link_libraries(cosmik-human PRIVATE cosmik_human_lib CLI11::CLI11)
