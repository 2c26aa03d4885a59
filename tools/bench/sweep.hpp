#pragma once
// `cosmik-bench --sweep`: planner-only step times over a grid of scenarios (their collision pair
// counts), K, T and thread counts, with the speed-up of each thread count over one thread.
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "tools/bench/report.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct SweepGrid {
  std::vector<std::string> scenarios;
  std::vector<int> samples{256, 512, 1000, 2000, 4000};
  std::vector<int> horizons{25, 50, 100};
  std::vector<int> threads{1, 2};  ///< 1 is added when missing: the baseline of the speed-ups
  int steps = 20;                  ///< timed steps per configuration
  int warmup = 3;                  ///< discarded steps before them
  WorkspaceMap workspace;          ///< where the robot does the scenarios' tasks
};

/// One configuration: scenario x K x T x threads.
struct SweepPoint {
  std::string scenario;
  int pairs = 0;
  int samples = 0;   ///< K as asked
  int rollouts = 0;  ///< K rounded up to whole lane blocks
  int horizon = 0;
  int threads = 0;
  Percentiles step_ms;
  /// p50 at 1 thread / p50 at `threads`, both timed in the same alternating loop; NaN at 1 thread.
  double speedup_p50 = std::numeric_limits<double>::quiet_NaN();
};

struct SweepScenario {
  std::string name;
  int pairs = 0;
  mppi::MppiConfig config;  ///< before the grid's K, T and threads
};

struct MachineInfo {
  unsigned cores = 0;            ///< std::thread::hardware_concurrency()
  int cores_available = 0;       ///< CPUs in this process's affinity mask
  std::string cpu_model;         ///< /proc/cpuinfo "model name"
  double loadavg_start = -1.0;   ///< 1-minute load average before and after the sweep
  double loadavg_end = -1.0;
};
MachineInfo machineInfo();

struct SweepResult {
  std::string method;
  SweepGrid grid;
  MachineInfo machine;
  std::vector<SweepScenario> scenarios;
  std::vector<SweepPoint> points;  ///< scenario-major, then K, T, threads
  double wall_s = 0.0;
};

/// Sorted, deduplicated thread counts with 1 in front; throws on counts below 1.
std::vector<int> sweepThreadCounts(std::vector<int> threads);

/// Runs the grid. `base_config` gives a scenario's planner settings (the grid then sets K, T
/// and threads). One progress line per (scenario, K, T) goes to `progress` unless it is null.
SweepResult runSweep(const SweepGrid& grid, const model::RobotDescription& robot,
                     const std::function<mppi::MppiConfig(const Scenario&)>& base_config, std::FILE* progress);

std::string formatSweepTable(const SweepResult& r);
nlohmann::json toJson(const SweepResult& r);

}  // namespace cosmik::bench
