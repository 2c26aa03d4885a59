#include "planner/gbmpc/gbmpc_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <IpIpoptApplication.hpp>

#include "planner/gbmpc/ocp_nlp.hpp"
#include "planner/model/kinematics.hpp"

namespace cosmik::gbmpc {

struct GbmpcPlanner::Solver {
  Solver(const model::RobotDescription& robot, const OcpDefinition& definition)
      : def(definition),
        clearances(robot),
        goal(robot),
        nlp(new OcpNlp(robot, def, clearances, goal)),
        app(IpoptApplicationFactory()) {}

  OcpDefinition def;
  ClearanceConstraints clearances;
  GoalResidual goal;
  Ipopt::SmartPtr<OcpNlp> nlp;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  std::vector<double> clearance_scratch_m;      ///< [pair], predictPlan's
  std::vector<Eigen::Isometry3d> X_world_body;  ///< predictPlan's
};

namespace {

OcpDefinition definition(const model::RobotDescription& robot, const mppi::MppiConfig& c, double rate_weight) {
  OcpDefinition d;
  d.dof = robot.model.dof();
  d.horizon = c.horizon;
  d.dt_s = c.dt_s;
  d.discount = c.discount;
  d.safety_margin_m = c.safety_margin_m;
  const mppi::CostWeights& w = c.weights;
  d.w_pos = w.goal_position;
  d.w_rot = w.goal_rotation;
  d.w_pos_T = w.terminal_goal_position;
  d.w_rot_T = w.terminal_goal_rotation;
  d.w_q = w.joint_position;
  d.w_v = w.joint_velocity;
  d.w_v_T = w.terminal_joint_velocity;
  d.w_u = w.control;
  d.w_rate = rate_weight;
  d.q_min_rad.resize(d.dof);
  d.q_max_rad.resize(d.dof);
  d.v_max_rad_s.resize(d.dof);
  d.a_max_rad_s2.resize(d.dof);
  // The limits exactly as the MPPI rollouts apply them (MppiPlanner's constructor).
  for (int j = 0; j < d.dof; ++j) {
    const model::JointLimits& lim = robot.model.joints[static_cast<std::size_t>(j)].limits;
    d.q_min_rad[j] = lim.q_min_rad + c.joint_limit_margin_rad;
    d.q_max_rad[j] = lim.q_max_rad - c.joint_limit_margin_rad;
    d.v_max_rad_s[j] = lim.v_max_rad_s * c.velocity_limit_fraction;
    d.a_max_rad_s2[j] = c.accelerationLimit(lim.a_max_rad_s2);
  }
  return d;
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

GbmpcPlanner::GbmpcPlanner(const model::RobotDescription& robot, const mppi::MppiConfig& config,
                           const GbmpcOptions& options)
    : robot_(robot), config_(config), options_(options), dof_(robot.model.dof()) {
  if (dof_ < 1 || dof_ > control::kPlanMaxDof)
    throw std::invalid_argument("robot: dof must be in [1, " + std::to_string(control::kPlanMaxDof) + "], got " +
                                std::to_string(dof_));
  if (const std::string err = config_.validate(dof_); !err.empty()) throw std::invalid_argument(err);
  if (config_.horizon > control::kPlanMaxStages)
    throw std::invalid_argument("horizon: must be <= " + std::to_string(control::kPlanMaxStages));
  if (const std::string err = options_.validate(); !err.empty()) throw std::invalid_argument("gbmpc." + err);
  solver_ = std::make_unique<Solver>(robot, definition(robot, config_, options_.control_rate_weight));
  Ipopt::OptionsList& o = *solver_->app->Options();
  o.SetStringValue("sb", "yes");  // no banner
  o.SetIntegerValue("print_level", options_.print_level);
  o.SetIntegerValue("max_iter", options_.max_iterations);
  o.SetNumericValue("tol", options_.tolerance);
  o.SetNumericValue("acceptable_tol", 10.0 * options_.tolerance);
  o.SetNumericValue("constr_viol_tol", options_.constraint_tolerance);
  o.SetNumericValue("acceptable_constr_viol_tol", options_.constraint_tolerance);
  o.SetStringValue("hessian_approximation", "exact");  // the Gauss-Newton Hessian of ocp_nlp.hpp
  if (solver_->app->Initialize() != Ipopt::Solve_Succeeded)
    throw std::runtime_error("gbmpc: Ipopt failed to initialise");
  a_rad_s2_.assign(static_cast<std::size_t>(config_.horizon * dof_), 0.0);
  last_solve_s_ = options_.max_solve_time_s;
}

GbmpcPlanner::~GbmpcPlanner() = default;

std::string GbmpcPlanner::setScene(const mppi::Scene& scene) {
  for (std::size_t i = 0; i < scene.capsules.size(); ++i) {
    const geometry::Capsule& c = scene.capsules[i];
    if (!finite(c.p0) || !finite(c.p1) || !std::isfinite(c.radius) || c.radius < 0.0)
      return "capsules[" + std::to_string(i) + "]: not finite or negative radius";
  }
  for (std::size_t i = 0; i < scene.moving.size(); ++i) {
    const mppi::MovingCapsule& m = scene.moving[i];
    if (m.index < 0 || m.index >= static_cast<int>(scene.capsules.size()))
      return "moving[" + std::to_string(i) + "].index: out of range";
    if (!finite(m.v_p0_m_s) || !finite(m.v_p1_m_s) || !std::isfinite(m.radius_rate_m_s))
      return "moving[" + std::to_string(i) + "]: velocity not finite";
  }
  for (std::size_t i = 0; i < scene.spheres.size(); ++i)
    if (!finite(scene.spheres[i].center) || !std::isfinite(scene.spheres[i].radius))
      return "spheres[" + std::to_string(i) + "]: not finite";
  for (std::size_t i = 0; i < scene.boxes.size(); ++i)
    if (!scene.boxes[i].X_frame_box.matrix().allFinite() || !finite(scene.boxes[i].half_extents))
      return "boxes[" + std::to_string(i) + "]: not finite";
  solver_->clearances.setScene(scene);
  return "";
}

void GbmpcPlanner::setGoal(const mppi::Goal& goal) { solver_->goal.setGoal(goal); }

void GbmpcPlanner::setJointReference(const Eigen::VectorXd& q_ref_rad) { q_ref_ = q_ref_rad; }

void GbmpcPlanner::reset() {
  std::fill(a_rad_s2_.begin(), a_rad_s2_.end(), 0.0);
  have_previous_ = false;
  last_t_ns_.reset();
}

const control::Plan& GbmpcPlanner::optimize(const mppi::JointState& x0) {
  int stages = 0;
  if (last_t_ns_)
    stages = static_cast<int>(std::lround(static_cast<double>(x0.t_ns - *last_t_ns_) * 1e-9 / config_.dt_s));
  shiftWarmStart(stages);
  prepareGuess(x0);
  solve();
  predictPlan(x0);
  last_t_ns_ = x0.t_ns;
  return plan_;
}

void GbmpcPlanner::adoptControls(const control::Plan& plan) {
  const int T = std::min(config_.horizon, plan.stages);
  std::fill(a_rad_s2_.begin(), a_rad_s2_.end(), 0.0);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < dof_; ++j)
      a_rad_s2_[static_cast<std::size_t>(t * dof_ + j)] =
          plan.a_rad_s2[static_cast<std::size_t>(t)][static_cast<std::size_t>(j)];
}

void GbmpcPlanner::shiftWarmStart(int stages) {
  if (stages <= 0 || !have_previous_) return;
  const int T = config_.horizon;
  const int s = std::min(stages, T);
  // Executed stages drop out; the tail coasts (zero acceleration), as MppiPlanner::shiftMean.
  std::copy(a_rad_s2_.begin() + s * dof_, a_rad_s2_.end(), a_rad_s2_.begin());
  std::fill(a_rad_s2_.end() - s * dof_, a_rad_s2_.end(), 0.0);
}

void GbmpcPlanner::prepareGuess(const mppi::JointState& x0) {
  if (!q_ref_) q_ref_ = x0.q_rad;
  OcpNlp& nlp = *solver_->nlp;
  nlp.setStep(x0.q_rad, x0.v_rad_s, *q_ref_);
  const OcpDefinition& d = solver_->def;
  // The warm start integrated from the new start, its accelerations clipped so that the speeds
  // stay within their bounds: a guess that meets the dynamics and the bounds, whatever the shift
  // did (a guess outside the bounds is pushed inside by Ipopt, which breaks the dynamics).
  std::vector<double>& z = nlp.guess();
  Eigen::VectorXd q = x0.q_rad, v = x0.v_rad_s;
  const double dt = d.dt_s;
  for (int t = 0; t < d.horizon; ++t)
    for (int j = 0; j < dof_; ++j) {
      double& a = a_rad_s2_[static_cast<std::size_t>(t * dof_ + j)];
      const double v_max = d.v_max_rad_s[j];
      a = std::clamp(std::clamp(a, (-v_max - v[j]) / dt, (v_max - v[j]) / dt), -d.a_max_rad_s2[j], d.a_max_rad_s2[j]);
      q[j] += v[j] * dt + 0.5 * a * dt * dt;
      v[j] += a * dt;
      z[static_cast<std::size_t>(nlp.ia(t, j))] = a;
      z[static_cast<std::size_t>(nlp.iq(t + 1, j))] = q[j];
      z[static_cast<std::size_t>(nlp.iv(t + 1, j))] = v[j];
    }
  const double latency_s = std::min(options_.max_solve_time_s, 1.5 * last_solve_s_);
  stats_.committed_stages =
      options_.compensate_latency ? std::clamp(static_cast<int>(std::ceil(latency_s / dt)), 1, d.horizon / 2) : 0;
  nlp.fixControls(stats_.committed_stages);
}

void GbmpcPlanner::solve() {
  OcpNlp& nlp = *solver_->nlp;
  // Compensating latency, the plan must be out before the committed stages have run, less what
  // the step does besides solving (the plan's clearance, the planner loop's contact guard).
  constexpr double kStepOverhead_s = 0.003;
  const double budget_s =
      options_.compensate_latency
          ? std::min(options_.max_solve_time_s, stats_.committed_stages * config_.dt_s - kStepOverhead_s)
          : options_.max_solve_time_s;
  nlp.setDeadline(std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                         std::chrono::duration<double>(budget_s)));
  const auto t0 = std::chrono::steady_clock::now();
  const Ipopt::ApplicationReturnStatus rc = solver_->app->OptimizeTNLP(solver_->nlp);
  last_solve_s_ = stats_.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  stats_.warm_started = have_previous_;
  const std::vector<double>& x = nlp.solution();
  const bool usable = rc != Ipopt::Invalid_Problem_Definition && rc != Ipopt::Invalid_Option &&
                      static_cast<int>(x.size()) == nlp.variableCount() &&
                      std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
  stats_.status = usable ? nlp.status() : SolveStatus::kFailed;
  stats_.iterations = nlp.iterations();
  stats_.objective = nlp.objective();
  stats_.constraint_violation = nlp.constraintViolation();
  if (!usable) return;  // the warm start stays the shifted guess
  for (int t = 0; t < config_.horizon; ++t)
    for (int j = 0; j < dof_; ++j)
      a_rad_s2_[static_cast<std::size_t>(t * dof_ + j)] = x[static_cast<std::size_t>(nlp.ia(t, j))];
  have_previous_ = true;
}

void GbmpcPlanner::predictPlan(const mppi::JointState& x0) {
  const OcpDefinition& d = solver_->def;
  plan_.t_start_ns = x0.t_ns;
  plan_.dt_s = d.dt_s;
  plan_.dof = dof_;
  plan_.stages = d.horizon;
  for (int j = 0; j < dof_; ++j) {
    plan_.q0_rad[static_cast<std::size_t>(j)] = x0.q_rad[j];
    plan_.v0_rad_s[static_cast<std::size_t>(j)] = x0.v_rad_s[j];
  }
  // The plan is the accelerations (clipped to the limits Ipopt relaxes by ~1e-8); its states are
  // the exact integration of them, which the clearance along it is measured on.
  ClearanceConstraints& clearances = solver_->clearances;
  const int scene_pairs = clearances.scenePairCount();  // the robot-obstacle pairs come first
  solver_->clearance_scratch_m.resize(static_cast<std::size_t>(clearances.pairCount()));
  std::vector<Eigen::Isometry3d>& X_world_body = solver_->X_world_body;
  Eigen::VectorXd q = x0.q_rad, v = x0.v_rad_s;
  double min_clearance = std::numeric_limits<double>::infinity();
  for (int t = 0; t < d.horizon; ++t) {
    for (int j = 0; j < dof_; ++j) {
      const double a =
          std::clamp(a_rad_s2_[static_cast<std::size_t>(t * dof_ + j)], -d.a_max_rad_s2[j], d.a_max_rad_s2[j]);
      plan_.a_rad_s2[static_cast<std::size_t>(t)][static_cast<std::size_t>(j)] = a;
      q[j] += v[j] * d.dt_s + 0.5 * a * d.dt_s * d.dt_s;
      v[j] += a * d.dt_s;
    }
    model::forwardKinematics(robot_.model, q, X_world_body);
    clearances.evaluate(X_world_body, (t + 1) * d.dt_s, solver_->clearance_scratch_m.data(), nullptr, nullptr);
    for (int p = 0; p < scene_pairs; ++p)
      min_clearance = std::min(min_clearance, solver_->clearance_scratch_m[static_cast<std::size_t>(p)]);
  }
  stats_.predicted_min_clearance_m = min_clearance;
}

}  // namespace cosmik::gbmpc
