# Tests of the real-time layer (rt/). One test file per header.
cosmik_add_test(rt_tests
  SOURCES
    triple_buffer_test.cpp
    spsc_ring_test.cpp
    latency_histogram_test.cpp
    periodic_loop_test.cpp
    thread_setup_test.cpp
  LIBS cosmik_rt
)

# The zero-allocation proof replaces the global operator new, so it gets its own executable.
cosmik_add_test(rt_periodic_loop_alloc_test
  SOURCES periodic_loop_alloc_test.cpp
  LIBS cosmik_rt cosmik_test_allocation_counter
)

# ThreadSanitizer cannot be combined with the tree-wide ASan of COSMIK_SANITIZE.
if(NOT COSMIK_SANITIZE)
  # ThreadSanitizer variant of the lock-free exchange tests (the same sources, including their
  # two-thread stress tests). Sanitizer flags apply to this target only.
  add_executable(rt_stress_tsan triple_buffer_test.cpp spsc_ring_test.cpp)
  cosmik_test_needs(rt_stress_tsan)
  target_link_libraries(rt_stress_tsan PRIVATE cosmik_rt GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_options(rt_stress_tsan PRIVATE -fsanitize=thread -g1 -O1)
  target_link_options(rt_stress_tsan PRIVATE -fsanitize=thread)
  add_test(NAME rt_stress_tsan
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/run_tsan.sh $<TARGET_FILE:rt_stress_tsan>)
  set_tests_properties(rt_stress_tsan PROPERTIES
    TIMEOUT 300
    ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1:abort_on_error=0:exitcode=66:second_deadlock_stack=1"
  )
endif()
