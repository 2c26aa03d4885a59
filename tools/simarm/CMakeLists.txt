# cosmik-simarm: the MuJoCo plant behind the motors' CAN protocol.
add_library(cosmik_simarm_lib STATIC sim_motor_bus.cpp foreign_traffic.cpp encoder_faults.cpp push.cpp)
target_include_directories(cosmik_simarm_lib PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_simarm_lib PUBLIC cosmik_arm cosmik_sim cosmik_motor cosmik_can Eigen3::Eigen)

add_executable(cosmik-simarm main.cpp)
target_link_libraries(cosmik-simarm PRIVATE cosmik_simarm_lib cosmik_model CLI11::CLI11)
