# cosmik_motor: MIT-mode motor protocol codec (CubeMars AK, Damiao DM). Pure byte-level code.
add_library(cosmik_motor
  motor_model.cpp
  damiao_status.cpp
  mit_codec.cpp
  motor_side_codec.cpp)
target_include_directories(cosmik_motor PUBLIC ${CMAKE_SOURCE_DIR})
target_compile_features(cosmik_motor PUBLIC cxx_std_20)
