add_subdirectory(torque_loop)
add_subdirectory(human_input)
add_subdirectory(config)
add_subdirectory(inputs)
