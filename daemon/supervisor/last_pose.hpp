#pragma once
// The arm's last known joint pose, kept in a file between runs of cosmikd: the torque loop checks
// the first feedback after a start against it (PlausibilityConfig::expected_start_q_rad), so an
// encoder that lost a turn, a re-zeroed motor or an arm moved while the daemon was down is
// noticed before the arm moves. Non-real-time (main thread).
//
// Format, YAML, one entry per joint by name (so a file of another robot is refused):
//   q_rad:
//     panda_joint1: 0.000123
//     ...
#include <array>
#include <optional>
#include <span>
#include <string>

#include "drivers/arm/arm_io.hpp"

namespace cosmik::daemon {

/// Joint positions in the robot's joint order (first joint_names.size() entries). [rad]
using JointPose = std::array<double, arm::kMaxJoints>;

/// Reads the pose kept at `path` for a robot whose joints are `joint_names`, in order.
/// std::nullopt when there is no such file (no history: nothing to compare with). Throws
/// std::invalid_argument naming the file and the reason when it cannot be read, is malformed, or
/// names other joints than the robot's (a file of another robot).
[[nodiscard]] std::optional<JointPose> readLastPose(const std::string& path, std::span<const std::string> joint_names);

/// Writes `q_rad` (one per joint name) to `path` so that it appears whole or not at all: written
/// and synced beside it (PATH.partial), then renamed over it. Throws std::runtime_error naming the
/// file and the reason when that fails (the previous file is then left as it was).
void writeLastPose(const std::string& path, std::span<const std::string> joint_names, std::span<const double> q_rad);

}  // namespace cosmik::daemon
