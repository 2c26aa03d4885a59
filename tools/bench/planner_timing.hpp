#pragma once
// Planner-only timing: planning steps on a scenario's fixed scene, no plant. Used by
// `cosmik-bench --planner-only` and `--sweep`.
#include <vector>

#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "tools/bench/report.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct PlannerTiming {
  int pairs = 0;     ///< planner.pairCount(): robot-scene plus self pairs
  int blocks = 0;    ///< lane blocks of the rollouts
  int rollouts = 0;  ///< blocks x mppi::kLanes (K rounded up to whole blocks)
  std::vector<int> threads;           ///< as asked
  std::vector<Percentiles> step_ms;   ///< per entry of `threads`, wall time per step. [ms]
  double exact_pair_fraction = 1.0;   ///< mean over the timed steps of StepStats::exact_pair_fraction
};

/// Times `steps` planning steps, after `warmup` discarded ones, of one planner per entry of
/// `threads` (otherwise configured as `config`) on the scene at t = 0, from the start pose toward
/// the first goal. Steps alternate between the planners so that all see the same machine load
/// and their ratios mean something on a shared machine. Throws when the scene is refused.
PlannerTiming timePlannerSteps(const Scenario& scenario, const model::RobotDescription& robot,
                               const mppi::MppiConfig& config, const std::vector<int>& threads, int steps, int warmup);

}  // namespace cosmik::bench
