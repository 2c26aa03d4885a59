# Hardware-in-the-loop on vcan in a VM (tests/hil/vcan-vm): the host-side checker of the candump
# recording, and its tests.
add_library(cosmik_hil_check STATIC candump_log.cpp bus_trace_check.cpp)
target_include_directories(cosmik_hil_check PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_hil_check PUBLIC cosmik_arm cosmik_motor cosmik_can)

add_executable(candump-check candump_check_main.cpp)
target_link_libraries(candump-check PRIVATE cosmik_hil_check CLI11::CLI11)

cosmik_add_test(hil_check_test
  SOURCES candump_log_test.cpp bus_trace_check_test.cpp
  LIBS cosmik_hil_check)
