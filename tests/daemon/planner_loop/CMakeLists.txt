cosmik_add_test(planner_loop_test
  SOURCES planner_loop_test.cpp
  LIBS cosmik_daemon)

cosmik_add_test(sample_budget_test
  SOURCES sample_budget_test.cpp
  LIBS cosmik_daemon)

cosmik_add_test(human_prediction_test
  SOURCES human_prediction_test.cpp
  LIBS cosmik_daemon)

cosmik_add_test(rollout_sampler_test
  SOURCES rollout_sampler_test.cpp
  LIBS cosmik_daemon)
