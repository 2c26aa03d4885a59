# cosmik_arm: arm driver over 1..M CAN buses (config, bus-load check, ArmIo over MIT motors).
add_library(cosmik_arm STATIC
  arm_driver_config.cpp
  bus_load.cpp
  joint_motor_fit.cpp
  make_bus.cpp
  master_filter.cpp
  arm_driver.cpp)
target_include_directories(cosmik_arm PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_arm PUBLIC cosmik_can cosmik_motor cosmik_rt cosmik_yaml_map cosmik_model)
