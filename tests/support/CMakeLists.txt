# Counting replacement of the global operator new: link it only into zero-allocation test binaries.
add_library(cosmik_test_allocation_counter STATIC allocation_counter.cpp)
target_include_directories(cosmik_test_allocation_counter PUBLIC ${CMAKE_SOURCE_DIR})

# Programs run by integration tests as child processes.
add_library(cosmik_test_child_process STATIC child_process.cpp)
target_include_directories(cosmik_test_child_process PUBLIC ${CMAKE_SOURCE_DIR})

# Runs a test inside a private network namespace (LCM multicast stays on this machine).
add_library(cosmik_test_private_netns STATIC private_netns.cpp)
target_include_directories(cosmik_test_private_netns PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_test_private_netns PUBLIC GTest::gtest PRIVATE cosmik_test_child_process)

# Steal time sampled while a test runs: evidence of the hypervisor's stalls.
add_library(cosmik_test_steal_recorder STATIC steal_recorder.cpp)
target_include_directories(cosmik_test_steal_recorder PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_test_steal_recorder PUBLIC Threads::Threads)

# What a timing test excuses as a host stall, and its retry loop.
add_library(cosmik_test_host_stall STATIC host_stall.cpp)
target_include_directories(cosmik_test_host_stall PUBLIC ${CMAKE_SOURCE_DIR})

# One CPU taken away in bursts, as a VM's host does: the stalls a host-stall test injects.
add_library(cosmik_test_cpu_staller STATIC cpu_staller.cpp)
target_include_directories(cosmik_test_cpu_staller PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_test_cpu_staller PUBLIC Threads::Threads)

# The operator key of the daemons tests start (signing goals, scenes and commands).
add_library(cosmik_test_operator_key STATIC test_operator_key.cpp)
target_include_directories(cosmik_test_operator_key PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(cosmik_test_operator_key PUBLIC cosmik_operator_mac)
