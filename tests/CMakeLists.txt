include(GoogleTest)

# cosmik_test_needs(target...): executables ctest runs or that a test starts. The target
# cosmik_tests builds only these, so tests/sanitize/run skips the benchmarks and the programs
# no test runs (each program's main is mostly CLI11, a costly compile under the sanitizers).
function(cosmik_test_needs)
  set_property(GLOBAL APPEND PROPERTY COSMIK_TEST_TARGETS ${ARGN})
endfunction()

# cosmik_add_test(NAME [SERIAL] SOURCES src... LIBS lib...)
# One GoogleTest executable per source area; tests are discovered into ctest individually.
# SERIAL: its tests never run beside another test (they drive SCHED_FIFO processes).
function(cosmik_add_test name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  cosmik_test_needs(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE COSMIK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set(props TIMEOUT 600)
  if(ARG_SERIAL)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
endfunction()

add_subdirectory(support)
add_subdirectory(rt)
add_subdirectory(planner)
add_subdirectory(drivers)
add_subdirectory(daemon)
add_subdirectory(tools)
# Multi-process tests that depend on 1 kHz timing cannot run instrumented (COSMIK_SANITIZE).
if(NOT COSMIK_SANITIZE)
  add_subdirectory(integration)
endif()
add_subdirectory(lcmtypes)
add_subdirectory(systemd)
add_subdirectory(package)
add_subdirectory(hil)

get_property(test_targets GLOBAL PROPERTY COSMIK_TEST_TARGETS)
add_custom_target(cosmik_tests)
add_dependencies(cosmik_tests ${test_targets})
