cosmik_add_test(bench_test
  SOURCES scenario_test.cpp episode_test.cpp
  LIBS cosmik_bench_lib fcl)
add_subdirectory(simarm)
add_subdirectory(human)
add_subdirectory(cli)
