# Torque loop on the MuJoCo plant behind the in-process simulated arm, in simulated time.
cosmik_add_test(torque_loop_test
  SOURCES torque_loop_test.cpp
  LIBS cosmik_torque_loop cosmik_sim)

# The zero-allocation proof replaces the global operator new, so it gets its own executable.
cosmik_add_test(torque_loop_alloc_test
  SOURCES torque_loop_alloc_test.cpp
  LIBS cosmik_torque_loop cosmik_sim Threads::Threads cosmik_test_allocation_counter)

# (Under COSMIK_SANITIZE the whole tree is instrumented and torque_loop_test covers this.)
if(NOT COSMIK_SANITIZE)
  # AddressSanitizer + UBSan variant of the behaviour tests; the loop's own sources are compiled
  # into it so they are instrumented (the libraries below are not).
  add_executable(torque_loop_test_asan
    torque_loop_test.cpp
    ${CMAKE_SOURCE_DIR}/daemon/torque_loop/loop_mode.cpp
    ${CMAKE_SOURCE_DIR}/daemon/torque_loop/torque_loop.cpp)
  cosmik_test_needs(torque_loop_test_asan)
  target_link_libraries(torque_loop_test_asan PRIVATE cosmik_control cosmik_model cosmik_rt cosmik_sim
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(torque_loop_test_asan PRIVATE COSMIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_compile_options(torque_loop_test_asan PRIVATE ${COSMIK_ASAN_UBSAN_FLAGS})
  target_link_options(torque_loop_test_asan PRIVATE -fsanitize=address,undefined)
  add_test(NAME torque_loop_test_asan COMMAND torque_loop_test_asan)
  set_tests_properties(torque_loop_test_asan PROPERTIES TIMEOUT 300)
endif()
