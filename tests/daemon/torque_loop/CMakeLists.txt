# Torque loop on the MuJoCo plant behind the in-process simulated arm, in simulated time.
cosmik_add_test(torque_loop_test
  SOURCES torque_loop_test.cpp
  LIBS cosmik_torque_loop cosmik_sim)

# The loop's reaction to a contact, on the plant with collision geometry.
cosmik_add_test(torque_loop_contact_test
  SOURCES torque_loop_contact_test.cpp
  LIBS cosmik_torque_loop cosmik_sim)

# Speed and separation monitoring: its geometry against FCL, and the loop at its pace on the plant.
cosmik_add_test(speed_separation_test
  SOURCES speed_separation_test.cpp
  LIBS cosmik_torque_loop cosmik_sim fcl)

# Not a ctest: one cycle of speed and separation monitoring, 11 robot capsules x N human ones.
find_package(benchmark REQUIRED)
add_executable(bench_speed_separation bench_speed_separation.cpp)
target_link_libraries(bench_speed_separation PRIVATE cosmik_torque_loop benchmark::benchmark)
target_compile_definitions(bench_speed_separation PRIVATE COSMIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The momentum observer against MuJoCo (applied forces, a box contact, free motion on the default
# plant), and its allocation proof (links the counting operator new).
cosmik_add_test(contact_detector_test
  SOURCES contact_detector_test.cpp
  LIBS cosmik_torque_loop cosmik_sim cosmik_test_allocation_counter)

# Not a ctest: one ContactDetector::update for the Panda.
find_package(benchmark REQUIRED)
add_executable(bench_contact_detector bench_contact_detector.cpp)
target_link_libraries(bench_contact_detector PRIVATE cosmik_torque_loop benchmark::benchmark)
target_compile_definitions(bench_contact_detector PRIVATE COSMIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The zero-allocation proof replaces the global operator new, so it gets its own executable.
cosmik_add_test(torque_loop_alloc_test
  SOURCES torque_loop_alloc_test.cpp
  LIBS cosmik_torque_loop cosmik_sim Threads::Threads cosmik_test_allocation_counter)

# Plausibility of motor feedback; its allocation proof links the counting operator new.
cosmik_add_test(feedback_plausibility_test
  SOURCES feedback_plausibility_test.cpp
  LIBS cosmik_torque_loop cosmik_test_allocation_counter)

# (Under COSMIK_SANITIZE the whole tree is instrumented and torque_loop_test covers this.)
if(NOT COSMIK_SANITIZE)
  # AddressSanitizer + UBSan variant of the behaviour tests; the loop's own sources are compiled
  # into it so they are instrumented (the libraries below are not).
  add_executable(torque_loop_test_asan
    torque_loop_test.cpp
    ${CMAKE_SOURCE_DIR}/daemon/torque_loop/feedback_plausibility.cpp
    ${CMAKE_SOURCE_DIR}/daemon/torque_loop/contact_detector.cpp
    ${CMAKE_SOURCE_DIR}/daemon/torque_loop/loop_mode.cpp
    ${CMAKE_SOURCE_DIR}/daemon/torque_loop/speed_separation.cpp
    ${CMAKE_SOURCE_DIR}/daemon/torque_loop/torque_loop.cpp)
  cosmik_test_needs(torque_loop_test_asan)
  target_link_libraries(torque_loop_test_asan PRIVATE cosmik_control cosmik_model cosmik_geometry cosmik_rt cosmik_sim
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(torque_loop_test_asan PRIVATE COSMIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(torque_loop_test_asan PRIVATE ${COSMIK_ASAN_UBSAN_FLAGS})
  target_link_options(torque_loop_test_asan PRIVATE -fsanitize=address,undefined)
  add_test(NAME torque_loop_test_asan COMMAND torque_loop_test_asan)
  set_tests_properties(torque_loop_test_asan PROPERTIES TIMEOUT 300)
endif()
