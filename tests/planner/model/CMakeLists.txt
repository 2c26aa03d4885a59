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

# OpenArm: its description against MuJoCo, and its capsules against the collision meshes' hull
# points (our coverage and FCL's capsule-point test must agree).
cosmik_add_test(openarm_model_test
  SOURCES openarm_test.cpp capsule_coverage_test.cpp
  LIBS cosmik_model cosmik_geometry mujoco::mujoco fcl)
