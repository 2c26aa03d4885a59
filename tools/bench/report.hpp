#pragma once
// Aggregation of episodes into the Table-I metrics, the JSON record and the printed table.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/gbmpc/gbmpc_options.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "tools/bench/episode.hpp"
#include "tools/bench/straight_line.hpp"

namespace cosmik::bench {

struct Percentiles {
  double mean = 0.0, p50 = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0;
};
Percentiles percentiles(std::vector<double> samples);

/// One (scenario, method) cell of the table: all its trials.
struct RunRecord {
  std::string scenario;
  std::string method;
  bool expect_infeasible = false;
  std::vector<std::uint64_t> seeds;
  std::vector<EpisodeResult> trials;
  StraightLineClearance straight_line;
  mppi::MppiConfig config;                 ///< the planner settings (GB-MPC: its costs, limits, horizon)
  std::optional<gbmpc::GbmpcOptions> gbmpc;  ///< set for GB-MPC rows: its solver settings
  std::vector<std::string> trajectory_csvs;   ///< per trial, with --trajectory: its CSV
};

/// A cell's trials in the table's terms.
struct Aggregate {
  double success_rate = 0;       ///< share of trials that succeeded
  double dist_cm = 0;            ///< mean final distance to the target. [cm]
  double min_dist_mean_cm = 0;   ///< mean over trials of the smallest clearance. [cm]
  double min_dist_worst_cm = 0;  ///< the smallest clearance of all trials. [cm]
  double smoothness = 0;         ///< mean of sum |dtau|^2 over the 1 kHz commands. [N^2 m^2]
  double episode_s = 0;          ///< mean simulated episode time. [s]
  int collisions = 0;            ///< trials that collided (with an obstacle or itself)
  Percentiles plan_ms;           ///< planner wall time per step over all trials' steps. [ms]
};
[[nodiscard]] Aggregate aggregate(const RunRecord& run);

nlohmann::json toJson(const mppi::MppiConfig& c);
nlohmann::json toJson(const RunRecord& run);
/// Prints the Table-I-like summary of several runs.
std::string formatTable(const std::vector<RunRecord>& runs);

}  // namespace cosmik::bench
