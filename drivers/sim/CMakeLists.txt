# MuJoCo plant of the arm.

# Debian's libmujoco-dev 2.2.2 exports /usr/include/libqhull_r/ as an include directory of
# mujoco::mujoco although no installed package provides it (MuJoCo's public headers do not need
# it), and CMake refuses to generate for any target that links it. Keep only directories that
# exist. Target properties are global, so this also covers mujoco users elsewhere in the tree.
if(TARGET mujoco::mujoco)
  get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_mujoco_existing_includes "")
  foreach(_dir IN LISTS _mujoco_includes)
    if(EXISTS "${_dir}")
      list(APPEND _mujoco_existing_includes "${_dir}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_existing_includes}")
endif()

add_library(cosmik_sim STATIC mujoco_arm.cpp sim_arm_io.cpp)
target_include_directories(cosmik_sim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_sim PUBLIC cosmik_model cosmik_plant_yaml Eigen3::Eigen PRIVATE mujoco::mujoco)

# The `plant` map of a simulated arm's config, without MuJoCo: cosmikd checks it too.
add_library(cosmik_plant_yaml STATIC plant_yaml.cpp)
target_include_directories(cosmik_plant_yaml PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_plant_yaml PUBLIC cosmik_model cosmik_yaml_map Eigen3::Eigen)
