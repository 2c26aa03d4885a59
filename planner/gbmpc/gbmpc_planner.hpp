#pragma once
// GB-MPC, the paper's gradient-based baseline: every planning step solves the MPPI planner's
// optimal control problem (its costs, its capsule pairs as constraints clearance >= d_th, its
// double integrator and joint limits; ocp_nlp.hpp) with Ipopt, warm-started from the previous
// step's solution shifted by the stages that have passed, and returns the solution as a plan.
// The stages the arm executes while a solve runs (its latency) keep the accelerations it
// executes meanwhile (GbmpcOptions::compensate_latency).
// Same interface as mppi::MppiPlanner, so the daemon's planner loop can run either.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/control/plan.hpp"
#include "planner/gbmpc/gbmpc_options.hpp"
#include "planner/gbmpc/solve_status.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "planner/mppi/mppi_planner.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::gbmpc {

/// What the last step's solve did.
struct SolveStats {
  SolveStatus status = SolveStatus::kFailed;
  int iterations = 0;                      ///< Ipopt iterations
  double objective = 0.0;                  ///< at the returned solution. [cost]
  double constraint_violation = 0.0;       ///< largest, at the returned solution. [m]
  double predicted_min_clearance_m = 0.0;  ///< robot-obstacle, along the plan as it will be executed. [m]
  bool warm_started = false;               ///< started from the previous step's solution
  int committed_stages = 0;                ///< stages kept as the arm executes them (latency)
  double solve_s = 0.0;                    ///< wall time of the solve. [s]
};

class GbmpcPlanner {
 public:
  /// `config` supplies horizon, dt, costs, the safety margin and the joint limits (as the MPPI
  /// planner applies them). Throws std::invalid_argument "field: reason" for invalid settings.
  GbmpcPlanner(const model::RobotDescription& robot, const mppi::MppiConfig& config, const GbmpcOptions& options);
  ~GbmpcPlanner();
  GbmpcPlanner(const GbmpcPlanner&) = delete;
  GbmpcPlanner& operator=(const GbmpcPlanner&) = delete;

  /// Replaces the obstacles. Returns "" or why the scene was refused (the old one is kept).
  [[nodiscard]] std::string setScene(const mppi::Scene& scene);
  void setGoal(const mppi::Goal& goal);
  /// Posture the state cost pulls toward (defaults to the first state seen).
  void setJointReference(const Eigen::VectorXd& q_ref_rad);
  /// Forgets the previous solution: the next step starts cold, from rest.
  void reset();

  /// One planning step from x0. The returned plan starts at x0.
  const control::Plan& optimize(const mppi::JointState& x0);
  /// The next step warm-starts from `plan`'s accelerations (a plan from the last optimize's start).
  void adoptControls(const control::Plan& plan);

  [[nodiscard]] const SolveStats& stats() const { return stats_; }

 private:
  struct Solver;

  void shiftWarmStart(int stages);
  void prepareGuess(const mppi::JointState& x0);
  void solve();
  void predictPlan(const mppi::JointState& x0);

  const model::RobotDescription& robot_;
  mppi::MppiConfig config_;
  GbmpcOptions options_;
  int dof_ = 0;
  std::unique_ptr<Solver> solver_;
  /// Accelerations of the previous solution [stage][joint], the warm start. [rad/s^2]
  std::vector<double> a_rad_s2_;
  bool have_previous_ = false;  ///< a_rad_s2_ comes from a solve
  /// Wall time of the last solve, the latency the next one plans for; before the first, the cap. [s]
  double last_solve_s_ = 0.0;
  std::optional<Eigen::VectorXd> q_ref_;
  std::optional<std::int64_t> last_t_ns_;
  control::Plan plan_;
  SolveStats stats_;
};

}  // namespace cosmik::gbmpc
