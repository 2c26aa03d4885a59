#pragma once
// Checks of every LCM input before it can reach the planner or the state machine: finite
// numbers, sane sizes and counts, the accepted frame, inside the configured boxes, plausible
// timestamps. Each check returns "" or the reason (naming the field); on a rejection the output
// is left untouched, so the caller keeps the last good value.
#include <cstdint>
#include <string>

#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/scene_t.hpp"
#include "daemon/config/daemon_config.hpp"
#include "daemon/inputs/input_frames.hpp"

namespace cosmik::daemon {

/// The only frame the daemon plans in: the robot base.
inline constexpr const char* kWorldFrame = "world";

/// Clock readings taken once per received message.
struct ReceiveTime {
  std::int64_t monotonic_ns = 0;  ///< CLOCK_MONOTONIC. [ns]
  std::int64_t wall_us = 0;       ///< CLOCK_REALTIME, the estimator's timestamp base. [us]
};

/// human_capsules_t: frame, counts, finite values, radius in (0, max_radius], endpoints inside
/// the human box, position std-devs in [0, max_radius] (the radii grow by uncertainty.sigmas of
/// them), capture time not ahead of our clock by more than max_future and not older than max_age
/// (data that is stale on arrival must not refresh the last good frame).
[[nodiscard]] std::string checkHumanCapsules(const human_capsules_t& msg, const HumanInputConfig& config,
                                             ReceiveTime now, HumanFrame& out);

/// scene_t: frame, counts within the frame's capacity, finite values, positive sizes, unit
/// quaternions, everything inside the human box (the sensing volume).
[[nodiscard]] std::string checkScene(const scene_t& msg, const HumanInputConfig& config, ReceiveTime now,
                                     SceneFrame& out);

/// goal_t: type, frame, unit quaternion, TCP target inside the goal box, tolerances in
/// (0, max]; joint goals: dof entries inside the joint limits.
[[nodiscard]] std::string checkGoal(const goal_t& msg, const model::RobotDescription& robot, const GoalPolicy& policy,
                                    ReceiveTime now, GoalFrame& out);

/// command_t: a known command; ENABLE and RESUME (they make the arm move) only when the config
/// accepts them (operator.accept_enable_resume).
[[nodiscard]] std::string checkCommand(const command_t& msg, bool accept_enable_resume);

/// a - b, saturated at the int64 range: a timestamp is any int64 on the wire.
[[nodiscard]] std::int64_t saturatingSub(std::int64_t a, std::int64_t b);

/// The capture instant of a frame stamped `utime_us` on the estimator's wall clock, as a
/// CLOCK_MONOTONIC time: arrival minus the implied transport latency, never after arrival nor
/// before boot (0), whatever `utime_us` holds.
[[nodiscard]] std::int64_t captureMonotonicNs(std::int64_t utime_us, ReceiveTime now);

}  // namespace cosmik::daemon
