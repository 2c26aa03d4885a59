#pragma once
// MPPI in joint space with acceleration control (shared/DESIGN.md §2). One call to optimize()
// is one planning step and reads like the algorithm:
//   shiftMean -> prepareProblem -> drawPeople -> sampleAndRollout -> scoreRollouts
//   -> computeWeights -> updateMean -> smoothMean -> predictPlan.
// Everything a step touches is allocated in the constructor.
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planner/control/plan.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/collision_set.hpp"
#include "planner/mppi/control_filter.hpp"
#include "planner/mppi/lane_kinematics.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "planner/mppi/person_draws.hpp"
#include "planner/mppi/rollout.hpp"
#include "planner/mppi/scene.hpp"
#include "planner/mppi/scoring/cat_scorer.hpp"
#include "planner/mppi/scoring/vanilla_scorer.hpp"
#include "planner/mppi/worker_pool.hpp"

namespace cosmik::mppi {

/// Target of the TCP in the world frame; without an orientation only the position counts.
struct Goal {
  Eigen::Vector3d p_world_tcp = Eigen::Vector3d::Zero();      ///< [m]
  std::optional<Eigen::Quaterniond> R_world_tcp;               ///< orientation, optional
};

/// Measured joint state the step starts from.
struct JointState {
  std::int64_t t_ns = 0;    ///< measurement instant on the controller's clock (CLOCK_MONOTONIC). [ns]
  Eigen::VectorXd q_rad;    ///< [rad]
  Eigen::VectorXd v_rad_s;  ///< [rad/s]
};

/// What one step found (reported in plan_t / the benchmark).
struct StepStats {
  double min_cost = 0.0;              ///< best rollout score L_k. [cost]
  double effective_samples = 0.0;     ///< 1 / sum eta^2. [-]
  double colliding_fraction = 0.0;    ///< rollouts whose predicted clearance went below 0. [-]
  double predicted_min_clearance_m = 0.0;       ///< of the new mean over the horizon. [m]
  double predicted_min_self_clearance_m = 0.0;  ///< of the new mean, self pairs. [m]
  double predicted_survival = 1.0;    ///< S_T of the new mean (CaT only, 1 for vanilla). [-]
  double collision_scale_m = 0.0;     ///< CaT c_max. [m]
  double stage_baseline = 0.0;        ///< CaT b. [cost]
  int shifted_stages = 0;             ///< warm-start shift applied before this step
  double exact_pair_fraction = 1.0;   ///< collision pairs the rollouts ran exactly, the rest culled. [-]
  /// The smoothed mean came closer than the margin and than the unsmoothed one, which was kept.
  bool smoothing_refused = false;
};

class MppiPlanner {
 public:
  /// Throws std::invalid_argument with "field: reason" for an invalid configuration.
  MppiPlanner(const model::RobotDescription& robot, const MppiConfig& config);

  /// Replaces the obstacles. Returns "" or why the scene was refused (the old one is kept).
  /// With config().person_draws on, every step draws its people from scene.person_std_m anew.
  [[nodiscard]] std::string setScene(const Scene& scene);
  void setGoal(const Goal& goal);
  /// Posture the state cost pulls toward (defaults to the first state seen).
  void setJointReference(const Eigen::VectorXd& q_ref_rad);
  /// Zero mean and forgotten CaT baselines: call between episodes.
  void reset();

  /// One planning step from the measured state. The returned plan starts at x0.
  const control::Plan& optimize(const JointState& x0);
  /// Replaces the mean control sequence by `plan`'s accelerations (the plan of the last
  /// optimize's start, e.g. control::brakePlan): when a different plan went out than the one
  /// optimized, the next step warm-starts from what the arm is doing.
  void adoptControls(const control::Plan& plan);

  [[nodiscard]] const StepStats& stats() const { return stats_; }
  [[nodiscard]] const MppiConfig& config() const { return config_; }
  [[nodiscard]] int pairCount() const { return collisions_.pairCount(); }
  /// Sets the rollouts of the following steps to `k`, clamped to [1, config().samples]; a
  /// planning loop that runs late lowers it to keep its period. Noise is keyed by block, so
  /// the first k rollouts are the ones a planner built with samples = k would draw.
  void setActiveSamples(int k);
  /// Rollouts per step now (config().samples unless setActiveSamples lowered it).
  [[nodiscard]] int samples() const { return active_samples_; }
  [[nodiscard]] int blocks() const { return active_blocks_; }
  /// Mean acceleration sequence [stage][joint]. [rad/s^2]
  [[nodiscard]] const std::vector<float>& mean() const { return mean_; }
  /// Per-rollout scores and weights of the last step (for tests and diagnostics).
  [[nodiscard]] std::span<const double> costs() const { return {cost_.data(), activeCount()}; }
  [[nodiscard]] std::span<const double> weights() const { return {weight_.data(), activeCount()}; }
  /// Per-rollout survival S_T of the last step (CaT; all 1 under vanilla scoring).
  [[nodiscard]] std::span<const float> survivals() const { return {survival_.data(), activeCount()}; }
  [[nodiscard]] const RolloutBuffers& rollouts() const { return rollouts_; }

 private:
  void shiftMean(int stages);
  void prepareProblem(const JointState& x0);
  void drawPeople();
  void sampleAndRollout();
  void scoreRollouts();
  void computeWeights();
  void updateMean();
  void smoothMean();
  void predictPlan(const JointState& x0);

  [[nodiscard]] std::size_t activeCount() const { return static_cast<std::size_t>(active_samples_); }

  MppiConfig config_;
  model::RobotModel model_;
  int dof_ = 0;
  int active_samples_ = 0;  ///< K of the next step, <= config_.samples
  int active_blocks_ = 0;   ///< lane blocks holding them
  LaneKinematics kinematics_;
  CollisionSet collisions_;
  /// PersonDraws: the scene as given (its people at their mean), the scratch a draw is made in,
  /// and one collision set per draw (capacities fixed in the constructor, like collisions_).
  Scene people_mean_;
  Scene people_draw_;
  std::vector<CollisionSet> person_draw_sets_;
  GaussianLanes person_rng_;
  RolloutProblem problem_;
  RolloutBuffers rollouts_;
  RolloutBuffers prediction_;
  RolloutBuffers unsmoothed_prediction_;  ///< of the mean before smoothing (when smoothing is on)
  std::vector<RolloutWorkspace> workspaces_;  // one per thread slot
  std::unique_ptr<WorkerPool> pool_;
  std::function<void(int, int)> rollout_task_;
  VanillaScorer vanilla_;
  CatScorer cat_;
  SavitzkyGolayFilter savgol_;
  std::vector<float> mean_;      ///< [stage][joint]
  std::vector<float> unsmoothed_;  ///< the mean before smoothMean(), [stage][joint]
  std::vector<double> accum_;    ///< [stage][joint] weighted sum scratch
  std::vector<double> cost_;     ///< [rollout]
  std::vector<double> weight_;   ///< [rollout]
  std::vector<float> survival_;  ///< [rollout]
  std::optional<Eigen::VectorXd> q_ref_;
  std::optional<std::int64_t> last_t_ns_;
  std::uint64_t step_ = 0;
  control::Plan plan_;
  StepStats stats_;
};

}  // namespace cosmik::mppi
