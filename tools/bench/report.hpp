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
};

nlohmann::json toJson(const mppi::MppiConfig& c);
nlohmann::json toJson(const RunRecord& run);
/// Prints the Table-I-like summary of several runs.
std::string formatTable(const std::vector<RunRecord>& runs);

}  // namespace cosmik::bench
