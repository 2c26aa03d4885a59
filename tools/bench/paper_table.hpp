#pragma once
// Table I of the paper (shared/reference/cosmik_mppi_paper.tex, "Simulation comparison of GB-MPC,
// vanilla MPPI and COSMIK-MPPI for collision avoidance"), as printed, to set beside ours. Its
// smoothness is its own measure (ours is sum |dtau|^2 at 1 kHz), and its scenarios 4-6 are ours
// only as it describes them (it gives no dimensions): the report says so.
#include <cmath>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

namespace cosmik::bench {

struct PaperRow {
  int scenario = 0;           ///< 1..6
  std::string_view method;    ///< as our runs name it: gbmpc | vanilla | cosmik
  double success = 0.0;
  double dist_to_target_cm = 0.0;
  double dist_to_obstacle_cm = 0.0;  ///< NaN where the paper prints "--" (no obstacle)
  double smoothness = 0.0;
  double comp_time_ms = 0.0;
};

inline constexpr double kNoObstacle = std::numeric_limits<double>::quiet_NaN();

inline constexpr PaperRow kPaperTable1[] = {
    {1, "gbmpc", 1.00, 1.05, kNoObstacle, 1.50, 15},     {1, "vanilla", 1.00, 1.88, kNoObstacle, 18.59, 22},
    {1, "cosmik", 1.00, 1.98, kNoObstacle, 20.14, 22},   {2, "gbmpc", 1.00, 0.51, 8.78, 2.31, 89},
    {2, "vanilla", 1.00, 1.79, 9.32, 20.83, 22},         {2, "cosmik", 1.00, 1.62, 10.65, 17.54, 22},
    {3, "gbmpc", 1.00, 0.26, 4.69, 2.18, 81},            {3, "vanilla", 1.00, 1.95, 4.09, 24.65, 22},
    {3, "cosmik", 1.00, 1.83, 5.35, 19.97, 22},          {4, "gbmpc", 0.00, 54.21, 23.10, 0.00, 415},
    {4, "vanilla", 1.00, 1.91, 3.57, 24.57, 22},         {4, "cosmik", 1.00, 1.95, 1.62, 20.72, 22},
    {5, "gbmpc", 0.00, 73.97, 14.87, 0.00, 1812},        {5, "vanilla", 1.00, 1.86, 4.35, 17.82, 22},
    {5, "cosmik", 1.00, 1.76, 5.87, 18.75, 22},          {6, "gbmpc", 0.00, 11.29, 4.75, 11.75, 80},
    {6, "vanilla", 0.00, 14.65, -0.91, 19.37, 21},       {6, "cosmik", 0.00, 11.99, 5.28, 69.57, 21},
};

/// Our scenario of each of the paper's six (its sc. 6 is the box across the path; the target
/// inside a box, s6_target_in_box, is ours alone).
inline constexpr std::pair<std::string_view, int> kPaperScenarios[] = {
    {"s1_free", 1},         {"s2_capsule", 2},      {"s3_long_capsule", 3},
    {"s4_pocket", 4},       {"s5_capsule_ring", 5}, {"s6_box_blocks_path", 6},
};

/// The paper's row for a shipped scenario (kPaperScenarios) and method, if any.
[[nodiscard]] inline std::optional<PaperRow> paperRow(std::string_view scenario, std::string_view method) {
  for (const auto& [name, number] : kPaperScenarios)
    if (name == scenario)
      for (const PaperRow& r : kPaperTable1)
        if (r.scenario == number && r.method == method) return r;
  return std::nullopt;
}

}  // namespace cosmik::bench
