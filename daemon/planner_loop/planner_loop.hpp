#pragma once
// The daemon's planner thread: every planning period it takes the newest robot state, human
// capsules, scene and goal, judges the age of the human data, runs one planning step (MPPI, or
// any other JointPlanner) and publishes the plan to the torque loop; it also decides when a
// goal is reached and when the arm must rest (operator STOP/HOLD, goal reached, stale human
// data under the stop policy), and then sends the torque loop a stop. It beats the planner
// heartbeat after every iteration, planning or not, so the torque loop can tell a silent
// planner from an idle one.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/config/daemon_config.hpp"
#include "daemon/inputs/input_frames.hpp"
#include "daemon/planner_loop/human_prediction.hpp"
#include "daemon/planner_loop/joint_planner.hpp"
#include "daemon/planner_loop/plan_report.hpp"
#include "daemon/planner_loop/rollout_sample.hpp"
#include "daemon/torque_loop/planner_link.hpp"
#include "planner/control/plan.hpp"
#include "planner/mppi/clearance_probe.hpp"
#include "planner/mppi/contact_guard.hpp"
#include "rt/triple_buffer.hpp"

namespace cosmik::daemon {

/// Buffers the planner thread works with; all owned by the caller. The planner reads the link's
/// states and the three inputs, and writes the link's commands and heartbeat and the reports.
struct PlannerPorts {
  PlannerLink& link;
  rt::TripleBuffer<HumanFrame>& human_in;
  rt::TripleBuffer<SceneFrame>& scene_in;
  rt::TripleBuffer<GoalFrame>& goal_in;
  rt::TripleBuffer<PlanReport>& reports_out;
  /// A handful of rollouts at lcm.rollouts_rate_hz (rollouts_t); null or rate 0: none.
  rt::TripleBuffer<RolloutSample>* rollouts_out = nullptr;
};

class PlannerLoop {
 public:
  /// Builds the MPPI planner (its worker threads inherit the calling thread's scheduling, so
  /// construct it on the planner thread after that thread's setup).
  PlannerLoop(const DaemonConfig& config, PlannerPorts ports);
  /// Plans with `planner` instead (the benchmark's other methods); the daemon runs MPPI.
  PlannerLoop(const DaemonConfig& config, PlannerPorts ports, std::unique_ptr<JointPlanner> planner);

  /// One iteration at time `now` (CLOCK_MONOTONIC). Planner thread only.
  void iterate(std::int64_t now_ns);

  // ---- requests from other threads (acted on at the next iteration) ----------------------
  /// Operator STOP/HOLD: bring the arm to rest and hold; the goal stays pending.
  void requestPause() noexcept { paused_.store(true, std::memory_order_release); }
  /// Operator RESUME: pursue the pending goal again.
  void requestResume() noexcept { paused_.store(false, std::memory_order_release); }
  /// Disable or shutdown: the pending goal is abandoned and no plan follows.
  void requestAbandon() noexcept { abandon_.store(true, std::memory_order_release); }

  [[nodiscard]] const PlanReport& lastReport() const { return report_; }

 private:
  void readInputs(std::int64_t now_ns);
  void adoptGoal(const GoalFrame& goal);
  void assembleObstacles(std::int64_t now_ns);
  [[nodiscard]] PlannerIdleReason whyIdle() const;
  void planStep(std::int64_t now_ns);
  /// The step just planned from `x0`, when rollouts_t is due.
  void sampleRollouts(std::int64_t now_ns, const mppi::JointState& x0);
  /// fault_injection (tests against the simulated arm): stall, throw or spoil `plan`.
  void injectFault(control::Plan& plan) const;
  void stopPublishing();
  void updateGoalProgress(std::int64_t now_ns);
  void publishReport(std::int64_t now_ns);
  /// A goal has been received (it stays the last one, whatever its state).
  [[nodiscard]] bool hasGoal() const { return goal_state_ != GoalState::kNone; }

  const DaemonConfig& config_;
  PlannerPorts ports_;
  std::unique_ptr<JointPlanner> planner_;
  mppi::ClearanceProbe probe_;
  mppi::ContactGuard guard_;
  std::vector<double> brake_a_max_rad_s2_;  ///< the rollouts' acceleration limits
  control::Plan brake_{};                   ///< the contact guard's alternative to a plan
  int dof_;

  // Inputs as of this iteration.
  RobotStateSample state_{};
  bool have_state_ = false;
  HumanFrame human_{};
  bool have_human_ = false;
  HumanMotionPredictor human_motion_;
  SceneFrame scene_{};
  bool have_scene_ = false;     ///< a scene_t replaced the configured static scene
  GoalFrame goal_{};
  std::int64_t last_goal_receive_ns_ = -1;
  mppi::Goal planner_goal_;

  // Obstacles planned against and checked by the contact guard: as seen (human capsules
  // inflated by age), the moving human capsules with their fitted velocities.
  mppi::Scene obstacles_;
  bool human_stale_ = false;
  double human_inflation_m_ = 0.0;
  bool scene_refused_ = false;

  // Publishing.
  std::uint64_t next_sequence_ = 1;  ///< numbers plans and stops alike (PlannerCommand)
  bool publishing_ = false;     ///< plans are going out (the loop may be tracking one)
  double last_compute_s_ = 0.0;
  std::int64_t next_rollouts_ns_ = 0;  ///< when the next rollouts_t is due. [ns]
  std::atomic<bool> paused_{false};
  std::atomic<bool> abandon_{false};

  // Goal progress.
  GoalState goal_state_ = GoalState::kNone;
  std::int64_t goals_reached_ = 0;
  std::int64_t settled_since_ns_ = -1;
  double goal_position_error_m_ = -1.0;
  double goal_orientation_error_rad_ = -1.0;

  PlanReport report_{};  ///< its plan is the newest published one, the plan replanning starts from
  std::uint64_t iteration_ = 0;
};

}  // namespace cosmik::daemon
