#include "planner/gbmpc/gbmpc_options.hpp"

#include <cmath>

namespace cosmik::gbmpc {

std::string GbmpcOptions::validate() const {
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  if (max_iterations < 1) return "max_iterations: must be >= 1, got " + std::to_string(max_iterations);
  if (!positive(max_solve_time_s)) return "max_solve_time_s: must be > 0, got " + std::to_string(max_solve_time_s);
  if (!positive(tolerance)) return "tolerance: must be > 0, got " + std::to_string(tolerance);
  if (!positive(constraint_tolerance))
    return "constraint_tolerance: must be > 0, got " + std::to_string(constraint_tolerance);
  if (!std::isfinite(control_rate_weight) || control_rate_weight < 0.0)
    return "control_rate_weight: must be >= 0, got " + std::to_string(control_rate_weight);
  if (print_level < 0 || print_level > 12) return "print_level: must be in [0, 12], got " + std::to_string(print_level);
  return "";
}

}  // namespace cosmik::gbmpc
