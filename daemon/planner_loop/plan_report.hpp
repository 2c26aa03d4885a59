#pragma once
// What the planner thread tells the LCM thread after every iteration (for plan_t and status_t):
// the plan it published, the step's statistics, goal progress and the state of the human input.
#include <cstdint>
#include <type_traits>

#include "planner/control/plan.hpp"

namespace cosmik::daemon {

/// status_t.GOAL_* values.
enum class GoalState : std::int8_t { kNone = 0, kActive = 1, kReached = 2, kAbandoned = 3 };

/// Why the planner is not publishing plans (it still beats its heartbeat).
enum class PlannerIdleReason : std::uint8_t {
  kNone,          ///< planning and publishing
  kNoState,       ///< no complete robot state yet
  kNoGoal,        ///< nothing to do
  kGoalReached,   ///< holding at the reached goal
  kPaused,        ///< operator STOP/HOLD
  kHumanStale,    ///< estimator silent (stop policy, or inflation beyond its bound)
  kArmNotReady,   ///< torque loop in fault or disabled
  kSceneRefused,  ///< the planner refused the obstacle set (too many primitives)
};

[[nodiscard]] const char* toString(PlannerIdleReason reason) noexcept;

struct PlanReport {
  std::uint64_t iteration = 0;        ///< planner iterations since start
  std::int64_t t_ns = 0;              ///< CLOCK_MONOTONIC at the end of the iteration. [ns]
  PlannerIdleReason idle = PlannerIdleReason::kNoState;
  bool planned = false;               ///< this iteration published `plan`
  control::Plan plan{};               ///< the newest published plan (sequence 0: none yet)
  /// CLOCK_MONOTONIC of the robot state that plan starts from (plan.t_start_ns is the torque
  /// loop's planned time, which lags it once a plan has been slowed). [ns]
  std::int64_t plan_state_ns = 0;
  double compute_time_s = 0.0;        ///< wall time of the last planning step. [s]
  // Statistics of the last planning step.
  double cost_min = 0.0, cost_mean = 0.0, cost_max = 0.0, cost_plan = 0.0;
  double effective_samples = 0.0;
  double survival_min = 1.0, survival_mean = 1.0, survival_max = 1.0;
  double terminated_fraction = 0.0;
  double predicted_min_clearance_m = 0.0;  ///< along the plan. [m]
  int rollouts = 0;
  bool cat_scoring = true;
  // Measured now.
  double measured_min_clearance_m = 0.0;   ///< robot at the measured q vs the obstacles planned against. [m]
  // Goal progress.
  std::int64_t goal_id = -1;
  GoalState goal_state = GoalState::kNone;
  std::int64_t goals_reached = 0;
  double goal_position_error_m = -1.0;      ///< -1: no goal
  double goal_orientation_error_rad = -1.0; ///< -1: no goal or a joint goal
  // Human input.
  bool human_stale = false;                 ///< older than max_age (or none yet and required)
  double human_age_s = -1.0;                ///< capture to now; -1: none yet. [s]
  double human_inflation_m = 0.0;           ///< added to every human radius (inflate policy). [m]
  int human_predicted = 0;                  ///< human capsules planned as changing along the horizon (moving, or resting and grown)
  std::uint64_t scene_refusals = 0;         ///< planner refused an obstacle set
  // The contact guard (planner/mppi/contact_guard.hpp).
  std::uint64_t contact_brakes = 0;         ///< plans replaced by the fastest stop since start
  double contact_brake_depth_m = 0.0;       ///< the last one's least clearance, inside the obstacles. [m]
  double contact_brake_at_s = 0.0;          ///< how far into that plan it came. [s]
  std::uint64_t contact_brakes_worse = 0;   ///< plans into contact kept: the brake touched too, and deeper
  /// Plans into contact whose brake touched too: the less deep of the two went out since start.
  std::uint64_t contact_both_touch = 0;
  double contact_both_touch_depth_m = 0.0;  ///< the last one's least clearance of the choice sent. [m]
};

static_assert(std::is_trivially_copyable_v<PlanReport>, "PlanReport crosses threads through a triple buffer");

}  // namespace cosmik::daemon
