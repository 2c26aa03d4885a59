# cosmik-fit-capsules: capsules fitted to a robot's collision meshes, checked with FCL.
add_executable(cosmik-fit-capsules main.cpp capsule_fit.cpp stl_mesh.cpp)
target_include_directories(cosmik-fit-capsules PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik-fit-capsules PRIVATE cosmik_model cosmik_geometry cosmik_yaml_map fcl CLI11::CLI11)
