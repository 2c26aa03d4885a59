cosmik_add_test(model_test
  SOURCES
    data_dir_test.cpp
    urdf_loader_test.cpp
    robot_description_test.cpp
    kinematics_test.cpp
    dynamics_test.cpp
    allocation_test.cpp
  LIBS cosmik_model mujoco::mujoco yaml-cpp cosmik_test_allocation_counter)

# Which capsule pairs the self-collision check needs: samples the Panda's joint space (~1e6 FK).
cosmik_add_test(self_pairs_test
  SOURCES self_pairs_test.cpp
  LIBS cosmik_model cosmik_geometry)
