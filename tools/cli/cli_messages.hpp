#pragma once
// The goal_t and command_t messages cosmik-cli sends, checked before they go out (and signed:
// lcmtypes/operator_mac.hpp).
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"

namespace cosmik::cli {

struct PoseGoalArgs {
  std::int64_t goal_id = 0;
  std::array<double, 3> p_world_ee_m{};                 ///< TCP position in world [m]
  std::array<double, 4> quat_world_ee_wxyz{0, 1, 0, 0};  ///< normalised before sending
  double position_tolerance_m = 0.02;
  double orientation_tolerance_rad = 0.1;
};

struct JointGoalArgs {
  std::int64_t goal_id = 0;
  std::vector<double> q_rad;
  double joint_tolerance_rad = 0.05;
};

/// Throw std::invalid_argument naming the option that is not finite / not positive / too long.
[[nodiscard]] goal_t makePoseGoal(const PoseGoalArgs& args, std::int64_t utime_us);
[[nodiscard]] goal_t makeJointGoal(const JointGoalArgs& args, std::int64_t utime_us);

/// COMMAND_* for enable, disable, hold, stop, resume.
[[nodiscard]] std::optional<std::int8_t> commandFromName(std::string_view name);
[[nodiscard]] command_t makeCommand(std::int8_t command, std::int64_t utime_us);

/// "cosmik-cli@<hostname>" (operator_auth_t.client), cut to its MAX_STRING_LENGTH.
[[nodiscard]] std::string clientName();

}  // namespace cosmik::cli
