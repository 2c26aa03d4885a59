#include "planner/mppi/mppi_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace cosmik::mppi {

MppiPlanner::MppiPlanner(const model::RobotDescription& robot, const MppiConfig& config)
    : config_(config), model_(robot.model), dof_(robot.model.dof()),
      cat_(config.cat, config.final_state_once) {
  if (dof_ < 1 || dof_ > kMaxDof || dof_ > control::kPlanMaxDof)
    throw std::invalid_argument("robot: dof must be in [1, 8], got " + std::to_string(dof_));
  if (const std::string err = config_.validate(dof_); !err.empty()) throw std::invalid_argument(err);
  if (config_.horizon > control::kPlanMaxStages)
    throw std::invalid_argument("horizon: must be <= " + std::to_string(control::kPlanMaxStages));

  const int blocks = (config_.samples + kLanes - 1) / kLanes;
  const bool savgol_enabled = config_.savgol_half_window > 0;
  setActiveSamples(config_.samples);
  kinematics_ = LaneKinematics(model_);
  const auto configureCollisions = [&](CollisionSet& set) {
    set.configure(robot.capsules, robot.self_pairs, config_.max_scene_capsules, config_.max_scene_spheres,
                  config_.max_scene_boxes, config_.horizon, config_.dt_s);
    if (robot.self_collision_margin_m) set.setSelfMargin(*robot.self_collision_margin_m);
    set.setPeopleSpeedCap(config_.people_speed_cap);
  };
  configureCollisions(collisions_);
  person_draw_sets_.resize(static_cast<std::size_t>(config_.person_draws.draws));
  for (CollisionSet& set : person_draw_sets_) configureCollisions(set);
  if (!person_draw_sets_.empty()) {
    // A scene within the capacities is copied into these without allocating.
    for (Scene* s : {&people_mean_, &people_draw_}) {
      s->capsules.reserve(static_cast<std::size_t>(config_.max_scene_capsules));
      s->spheres.reserve(static_cast<std::size_t>(config_.max_scene_spheres));
      s->boxes.reserve(static_cast<std::size_t>(config_.max_scene_boxes));
      s->moving.reserve(static_cast<std::size_t>(config_.max_scene_capsules));
      s->person_std_m.reserve(static_cast<std::size_t>(config_.max_scene_capsules));
    }
  }
  rollouts_.reset(blocks, config_.horizon, dof_);
  prediction_.reset(1, config_.horizon, dof_);
  unsmoothed_prediction_.reset(savgol_enabled ? 1 : 0, config_.horizon, dof_);
  workspaces_.resize(static_cast<std::size_t>(config_.threads));
  for (RolloutWorkspace& ws : workspaces_) collisions_.prepare(ws.collision);
  pool_ = std::make_unique<WorkerPool>(config_.threads);
  mean_.assign(static_cast<std::size_t>(config_.horizon) * dof_, 0.f);
  unsmoothed_.assign(savgol_enabled ? mean_.size() : 0, 0.f);
  accum_.assign(mean_.size(), 0.0);
  cost_.assign(static_cast<std::size_t>(config_.samples), 0.0);
  weight_.assign(cost_.size(), 0.0);
  survival_.assign(cost_.size(), 1.f);

  vanilla_.weights = config_.weights;  // its base: the constraint penalty weights
  vanilla_.final_state_once = config_.final_state_once;
  savgol_ = SavitzkyGolayFilter(config_.savgol_half_window, config_.savgol_order, dof_, config_.horizon);

  // Constant parts of the rollout problem.
  RolloutProblem& p = problem_;
  p.kinematics = &kinematics_;
  const model::Frame& tcp = model_.frames.at(static_cast<std::size_t>(robot.tcp_frame));
  p.tcp = LaneKinematics::makeFixedFrame(tcp.body, tcp.X_body_frame);
  p.collisions = &collisions_;
  p.person_draws = person_draw_sets_.data();
  p.person_draw_count = static_cast<int>(person_draw_sets_.size());
  p.dof = dof_;
  p.horizon = config_.horizon;
  p.dt_s = static_cast<float>(config_.dt_s);
  for (int j = 0; j < dof_; ++j) {
    const auto& lim = model_.joints[j].limits;
    p.limits.q_min_rad[j] = static_cast<float>(lim.q_min_rad + config_.joint_limit_margin_rad);
    p.limits.q_max_rad[j] = static_cast<float>(lim.q_max_rad - config_.joint_limit_margin_rad);
    p.limits.v_max_rad_s[j] = static_cast<float>(lim.v_max_rad_s * config_.velocity_limit_fraction);
    p.a_max_rad_s2[j] = static_cast<float>(config_.accelerationLimit(lim.a_max_rad_s2));
    p.noise_std_rad_s2[j] = static_cast<float>(config_.noise_std_rad_s2[j]);
  }
  p.limits.v_weight_s = static_cast<float>(config_.dt_s);
  p.wide_noise_every = config_.wide_noise_every;
  p.noise_correlation = static_cast<float>(config_.noise_correlation);
  p.wide_noise_scale = static_cast<float>(config_.wide_noise_scale);
  p.safety_margin_m = static_cast<float>(config_.safety_margin_m);
  p.costs = critics::TaskCritics::params(config_.weights);
  p.mean_rad_s2 = mean_.data();

  rollout_task_ = [this](int block, int slot) {
    rolloutBlock(problem_, block, workspaces_[static_cast<std::size_t>(slot)], rollouts_);
  };
}

void MppiPlanner::setActiveSamples(int k) {
  active_samples_ = std::clamp(k, 1, config_.samples);
  active_blocks_ = (active_samples_ + kLanes - 1) / kLanes;
}

std::string MppiPlanner::setScene(const Scene& scene) {
  if (!person_draw_sets_.empty()) {
    for (std::size_t i = 0; i < scene.person_std_m.size(); ++i)
      if (!std::isfinite(scene.person_std_m[i]) || scene.person_std_m[i] < 0.0)
        return "scene: person_std_m[" + std::to_string(i) + "]: must be finite and >= 0";
  }
  if (std::string err = collisions_.setScene(scene); !err.empty()) return err;
  if (!person_draw_sets_.empty()) people_mean_ = scene;
  return {};
}

void MppiPlanner::setGoal(const Goal& goal) {
  critics::GoalPoseF& g = problem_.costs.of<critics::GoalPoseCost>().goal;
  for (int i = 0; i < 3; ++i) g.p_world_goal[i] = static_cast<float>(goal.p_world_tcp[i]);
  g.has_orientation = goal.R_world_tcp.has_value();
  if (g.has_orientation) {
    const Eigen::Matrix3d R = goal.R_world_tcp->normalized().toRotationMatrix();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) g.R_world_goal[3 * r + c] = static_cast<float>(R(r, c));
  }
  // The task cost scale changes with the goal: let the reward baselines re-learn it.
  cat_.reset();
}

void MppiPlanner::setJointReference(const Eigen::VectorXd& q_ref_rad) { q_ref_ = q_ref_rad; }

void MppiPlanner::reset() {
  std::fill(mean_.begin(), mean_.end(), 0.f);
  cat_.reset();
  savgol_.clearHistory();
  last_t_ns_.reset();
  step_ = 0;
}

const control::Plan& MppiPlanner::optimize(const JointState& x0) {
  int stages = 0;
  if (last_t_ns_) stages = static_cast<int>(std::lround(static_cast<double>(x0.t_ns - *last_t_ns_) * 1e-9 / config_.dt_s));
  shiftMean(stages);
  prepareProblem(x0);
  drawPeople();
  sampleAndRollout();
  scoreRollouts();
  computeWeights();
  updateMean();
  smoothMean();
  predictPlan(x0);
  stats_.shifted_stages = stages;
  last_t_ns_ = x0.t_ns;
  ++step_;
  return plan_;
}

void MppiPlanner::adoptControls(const control::Plan& plan) {
  const int T = std::min(config_.horizon, plan.stages);
  for (int t = 0; t < T; ++t)
    for (int j = 0; j < dof_; ++j) mean_[static_cast<std::size_t>(t) * dof_ + j] = static_cast<float>(plan.a_rad_s2[t][j]);
  std::fill(mean_.begin() + static_cast<std::ptrdiff_t>(T) * dof_, mean_.end(), 0.f);
}

void MppiPlanner::shiftMean(int stages) {
  if (stages <= 0) return;
  const int T = config_.horizon;
  const int s = std::min(stages, T);
  // Stages already executed drop out; the tail is refilled with zero acceleration (coast).
  savgol_.pushHistory(mean_.data(), s);
  std::copy(mean_.begin() + static_cast<std::ptrdiff_t>(s) * dof_, mean_.end(), mean_.begin());
  std::fill(mean_.end() - static_cast<std::ptrdiff_t>(s) * dof_, mean_.end(), 0.f);
}

void MppiPlanner::prepareProblem(const JointState& x0) {
  if (!q_ref_) q_ref_ = x0.q_rad;
  for (int j = 0; j < dof_; ++j) {
    problem_.q0_rad[j] = static_cast<float>(x0.q_rad[j]);
    problem_.v0_rad_s[j] = static_cast<float>(x0.v_rad_s[j]);
    problem_.costs.of<critics::JointStateCost>().q_ref_rad[j] = static_cast<float>((*q_ref_)[j]);
  }
  problem_.noise_key = config_.seed * 0x100000001B3ull + step_;
}

void MppiPlanner::drawPeople() {
  // Keyed by the step's noise: a seed gives the same draws, and each draw its own.
  for (std::size_t d = 0; d < person_draw_sets_.size(); ++d) {
    mppi::drawPeople(people_mean_, config_.person_draws.clip_sigmas,
                     personDrawKey(problem_.noise_key, static_cast<int>(d)), person_rng_, people_draw_);
    // The mean's sizes and motion, accepted by setScene already; shifts are finite.
    static_cast<void>(person_draw_sets_[d].setScene(people_draw_));
  }
}

void MppiPlanner::sampleAndRollout() {
  for (RolloutWorkspace& ws : workspaces_) ws.collision.exact_pairs = ws.collision.culled_pairs = 0;
  pool_->run(active_blocks_, rollout_task_);
  long exact = 0, culled = 0;
  for (const RolloutWorkspace& ws : workspaces_) {
    exact += ws.collision.exact_pairs;
    culled += ws.collision.culled_pairs;
  }
  stats_.exact_pair_fraction = exact + culled > 0 ? static_cast<double>(exact) / static_cast<double>(exact + culled) : 1.0;
}

void MppiPlanner::scoreRollouts() {
  if (config_.scoring == Scoring::kCat) {
    cat_.score(rollouts_, active_samples_, config_.discount, cost_.data(), survival_.data());
  } else {
    vanilla_.score(rollouts_, active_samples_, config_.discount, cost_.data());
  }
}

void MppiPlanner::computeWeights() {
  const int K = active_samples_;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < K; ++k) best = std::min(best, cost_[k]);
  double sum = 0.0;
  for (int k = 0; k < K; ++k) {
    weight_[k] = std::isfinite(cost_[k]) ? std::exp(-(cost_[k] - best) / config_.temperature) : 0.0;
    sum += weight_[k];
  }
  double sum_sq = 0.0;
  int colliding = 0;
  for (int k = 0; k < K; ++k) {
    weight_[k] /= sum;
    sum_sq += weight_[k] * weight_[k];
    colliding += rollouts_.min_clearance[k] < 0.f ? 1 : 0;
  }
  stats_.min_cost = best;
  stats_.effective_samples = 1.0 / sum_sq;
  stats_.colliding_fraction = static_cast<double>(colliding) / K;
  stats_.collision_scale_m = cat_.collisionScale();
  stats_.stage_baseline = cat_.stageBaseline();
}

void MppiPlanner::updateMean() {
  const int T = config_.horizon;
  std::fill(accum_.begin(), accum_.end(), 0.0);
  for (int k = 0; k < active_samples_; ++k) {
    const double eta = weight_[k];
    if (eta < 1e-12) continue;  // negligible contribution; skipping keeps the update cheap
    const int b = k / kLanes, l = k % kLanes;
    for (int t = 0; t < T; ++t) {
      const float (*a)[kLanes] = rollouts_.controlsAt(b, t);
      double* acc = accum_.data() + static_cast<std::size_t>(t) * dof_;
      for (int j = 0; j < dof_; ++j) acc[j] += eta * a[j][l];
    }
  }
  const double alpha = config_.step_size;
  for (std::size_t i = 0; i < mean_.size(); ++i)
    mean_[i] = static_cast<float>((1.0 - alpha) * mean_[i] + alpha * accum_[i]);
}

void MppiPlanner::smoothMean() {
  stats_.smoothing_refused = false;
  if (!savgol_.enabled()) return;
  std::copy(mean_.begin(), mean_.end(), unsmoothed_.begin());
  savgol_.apply(mean_.data());
  // Smoothing must not cost safety: a smoothed mean that comes inside a margin, and further than
  // the weighted average itself, gives way to it (a sharp evasion is what the filter blunts).
  const float self_margin = collisions_.selfMargin(problem_.safety_margin_m);
  const auto inside_margin = [&](const RolloutBuffers& b) {
    return std::max(problem_.safety_margin_m - b.min_clearance[0], self_margin - b.min_self_clearance[0]);
  };
  rolloutSequence(problem_, mean_.data(), 0, workspaces_[0], prediction_);
  const float smoothed = inside_margin(prediction_);
  if (smoothed <= 0.f) return;
  rolloutSequence(problem_, unsmoothed_.data(), 0, workspaces_[0], unsmoothed_prediction_);
  if (inside_margin(unsmoothed_prediction_) >= smoothed) return;
  std::copy(unsmoothed_.begin(), unsmoothed_.end(), mean_.begin());
  std::swap(prediction_, unsmoothed_prediction_);  // the unsmoothed mean's rollout is the prediction
  stats_.smoothing_refused = true;
}

void MppiPlanner::predictPlan(const JointState& x0) {
  // With the filter on, smoothMean() has rolled out the mean it kept.
  if (!savgol_.enabled()) rolloutSequence(problem_, mean_.data(), 0, workspaces_[0], prediction_);
  stats_.predicted_min_clearance_m = prediction_.min_clearance[0];
  stats_.predicted_min_self_clearance_m = prediction_.min_self_clearance[0];
  if (config_.scoring == Scoring::kCat) {
    double S = 1.0;
    for (int t = 0; t < config_.horizon; ++t) {
      const std::size_t i = prediction_.stageIndex(0, t);
      S *= 1.0 - cat_.hazard(prediction_.collision_violation[i], prediction_.limit_violation[i]);
    }
    stats_.predicted_survival = S;
  } else {
    stats_.predicted_survival = 1.0;
  }

  plan_.t_start_ns = x0.t_ns;
  plan_.dt_s = config_.dt_s;
  plan_.dof = dof_;
  plan_.stages = config_.horizon;
  for (int j = 0; j < dof_; ++j) {
    plan_.q0_rad[j] = x0.q_rad[j];
    plan_.v0_rad_s[j] = x0.v_rad_s[j];
  }
  // The plan carries the accelerations the rollout model actually applied (clipped).
  for (int t = 0; t < config_.horizon; ++t) {
    const float (*a)[kLanes] = prediction_.controlsAt(0, t);
    for (int j = 0; j < dof_; ++j) plan_.a_rad_s2[t][j] = a[j][0];
  }
}

}  // namespace cosmik::mppi
