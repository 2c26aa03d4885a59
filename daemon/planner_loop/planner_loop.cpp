#include "daemon/planner_loop/planner_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "daemon/planner_loop/mppi_joint_planner.hpp"
#include "planner/control/brake_plan.hpp"
#include "planner/control/replan_start.hpp"
#include "planner/model/kinematics.hpp"

namespace cosmik::daemon {
namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

Eigen::Quaterniond quat(const std::array<double, 4>& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

geometry::Capsule capsule(const WorldCapsule& c, double inflation_m) {
  return {vec(c.p_a_m), vec(c.p_b_m), c.radius_m + inflation_m};
}

}  // namespace

const char* toString(PlannerIdleReason reason) noexcept {
  switch (reason) {
    case PlannerIdleReason::kNone: return "planning";
    case PlannerIdleReason::kNoState: return "no robot state yet";
    case PlannerIdleReason::kNoGoal: return "no goal";
    case PlannerIdleReason::kGoalReached: return "goal reached";
    case PlannerIdleReason::kPaused: return "paused by operator";
    case PlannerIdleReason::kHumanStale: return "human data stale";
    case PlannerIdleReason::kArmNotReady: return "arm in fault or disabled";
    case PlannerIdleReason::kSceneRefused: return "obstacle set refused";
  }
  return "?";
}

PlannerLoop::PlannerLoop(const DaemonConfig& config, PlannerPorts ports)
    : PlannerLoop(config, ports, std::make_unique<MppiJointPlanner>(config)) {}

PlannerLoop::PlannerLoop(const DaemonConfig& config, PlannerPorts ports, std::unique_ptr<JointPlanner> planner)
    : config_(config),
      ports_(ports),
      planner_(std::move(planner)),
      probe_(config.robot),
      guard_(config.robot, config.contact_guard),
      dof_(config.robot.model.dof()),
      human_motion_(config.human.prediction, config.human.speed_bound_m_s,
                    std::chrono::duration<double>(config.human.max_age).count()) {
  for (const model::Joint& j : config.robot.model.joints)
    brake_a_max_rad_s2_.push_back(config.planner.accelerationLimit(j.limits.a_max_rad_s2));
  obstacles_.capsules.reserve(static_cast<std::size_t>(config.planner.max_scene_capsules));
  obstacles_.spheres.reserve(static_cast<std::size_t>(config.planner.max_scene_spheres));
  obstacles_.boxes.reserve(static_cast<std::size_t>(config.planner.max_scene_boxes));
  obstacles_.moving.reserve(static_cast<std::size_t>(kMaxHumanCapsules));
  obstacles_.person_std_m.reserve(static_cast<std::size_t>(kMaxHumanCapsules));
}

void PlannerLoop::iterate(std::int64_t now_ns) {
  ++iteration_;
  readInputs(now_ns);
  assembleObstacles(now_ns);
  updateGoalProgress(now_ns);
  const PlannerIdleReason idle = whyIdle();
  if (idle == PlannerIdleReason::kNone) {
    planStep(now_ns);
  } else {
    stopPublishing();
  }
  report_.idle = idle;
  report_.planned = idle == PlannerIdleReason::kNone;
  publishReport(now_ns);
  ports_.link.heartbeat.beatFromPlanner(now_ns);
}

void PlannerLoop::readInputs(std::int64_t) {
  if (const RobotStateSample* s = ports_.link.states.tryReadFromReader(); s != nullptr && s->valid) {
    state_ = *s;
    have_state_ = true;
  }
  if (const HumanFrame* h = ports_.human_in.tryReadFromReader(); h != nullptr && h->receive_ns != 0) {
    human_ = *h;
    have_human_ = true;
    human_motion_.observe(*h);
  }
  if (const SceneFrame* s = ports_.scene_in.tryReadFromReader(); s != nullptr && s->receive_ns != 0) {
    scene_ = *s;
    have_scene_ = true;
  }
  if (const GoalFrame* g = ports_.goal_in.tryReadFromReader();
      g != nullptr && g->receive_ns != 0 && g->receive_ns != last_goal_receive_ns_) {
    last_goal_receive_ns_ = g->receive_ns;
    adoptGoal(*g);
  }
  if (abandon_.exchange(false, std::memory_order_acq_rel) && goal_state_ == GoalState::kActive)
    goal_state_ = GoalState::kAbandoned;
  // A fault ends the goal: after it the operator re-enables and sends a new one.
  if (have_state_ && (state_.mode == LoopMode::kFault || state_.mode == LoopMode::kDisabled) &&
      goal_state_ == GoalState::kActive)
    goal_state_ = GoalState::kAbandoned;
}

void PlannerLoop::adoptGoal(const GoalFrame& goal) {
  goal_ = goal;
  if (goal.joint_goal) {
    Eigen::VectorXd q(dof_);
    for (int j = 0; j < dof_; ++j) q[j] = goal.q_rad[static_cast<std::size_t>(j)];
    std::vector<Eigen::Isometry3d> X_world_body;
    model::forwardKinematics(config_.robot.model, q, X_world_body);
    const Eigen::Isometry3d X = model::framePose(config_.robot.model, X_world_body, config_.robot.tcp_frame);
    planner_goal_ = {X.translation(), Eigen::Quaterniond(X.linear())};
    planner_->setJointReference(q);
  } else {
    planner_goal_ = {vec(goal.p_world_tcp_m), quat(goal.quat_world_tcp_wxyz)};
  }
  planner_->setGoal(planner_goal_);
  goal_state_ = GoalState::kActive;
  settled_since_ns_ = -1;
}

void PlannerLoop::assembleObstacles(std::int64_t now_ns) {
  obstacles_.capsules.clear();
  obstacles_.spheres.clear();
  obstacles_.boxes.clear();
  obstacles_.moving.clear();
  obstacles_.person_std_m.clear();
  if (have_scene_) {
    for (int i = 0; i < scene_.n_capsules; ++i) obstacles_.capsules.push_back(capsule(scene_.capsules[static_cast<std::size_t>(i)], 0.0));
    for (int i = 0; i < scene_.n_spheres; ++i) {
      const WorldSphere& s = scene_.spheres[static_cast<std::size_t>(i)];
      obstacles_.spheres.push_back({vec(s.center_m), s.radius_m});
    }
    for (int i = 0; i < scene_.n_boxes; ++i) {
      const WorldBoxObstacle& b = scene_.boxes[static_cast<std::size_t>(i)];
      geometry::Box box;
      box.X_frame_box.translation() = vec(b.center_m);
      box.X_frame_box.linear() = quat(b.quat_wxyz).toRotationMatrix();
      box.half_extents = vec(b.half_extents_m);
      obstacles_.boxes.push_back(box);
    }
  } else {
    obstacles_.capsules = config_.static_scene.capsules;
    obstacles_.spheres = config_.static_scene.spheres;
    obstacles_.boxes = config_.static_scene.boxes;
  }

  const HumanInputConfig& h = config_.human;
  const FaultInjection& f = config_.fault_injection;
  // Injected: the person is not there for the planner (the torque loop still sees them).
  const bool blind = f.planner == PlannerFault::kBlind && static_cast<std::int64_t>(iteration_) >= f.at_plan;
  const bool seen = have_human_ && !blind;
  const double age_s = seen ? static_cast<double>(now_ns - human_.capture_ns) * 1e-9 : -1.0;
  const bool stale = seen ? age_s > std::chrono::duration<double>(h.max_age).count() : h.required && !blind;
  // Where the person can be by now: the capsules grown by how far a body part can have moved
  // since the capture (always with inflate_by_age, else only under the stale inflate policy).
  human_inflation_m_ = seen && (h.inflate_by_age || stale) ? std::max(0.0, age_s) * h.speed_bound_m_s : 0.0;
  bool usable = seen;
  if (stale && seen)
    usable = h.stale_policy == StaleHumanPolicy::kInflate && human_inflation_m_ <= h.max_inflation_m;
  human_stale_ = stale && !usable;
  report_.human_predicted = 0;
  const int first_human = static_cast<int>(obstacles_.capsules.size());
  obstacles_.first_person_capsule = first_human;
  if (usable) {
    // Sampling the person: the planner's capsules keep residual_sigmas of the frame's inflation
    // and carry the std-dev, from which each rollout block sees its own draw (mppi::PersonDraws).
    // The frame itself, and so the torque loop's person, keeps all of it.
    const HumanUncertaintyConfig& u = h.uncertainty;
    const bool sample = u.mode == HumanUncertaintyMode::kSample;
    for (int i = 0; i < human_.n; ++i) {
      const WorldCapsule& c = human_.capsules[static_cast<std::size_t>(i)];
      double grow_m = human_inflation_m_;
      if (sample) {
        grow_m += (u.residual_sigmas - u.sigmas) * c.position_std_m;
        obstacles_.person_std_m.push_back(c.position_std_m);
      }
      obstacles_.capsules.push_back(capsule(c, grow_m));
    }
    // The moving parts go on at their fitted velocity from the capture, for lookahead_s past now
    // (and with a rest growth the resting ones grow in place).
    report_.human_predicted = human_motion_.appendPredicted(first_human, obstacles_.moving);
  }
  human_motion_.setExtrapolation(age_s, obstacles_);
  report_.human_stale = stale;
  report_.human_age_s = age_s;
  report_.human_inflation_m = usable ? human_inflation_m_ : 0.0;

  const std::string refused = planner_->setScene(obstacles_);
  scene_refused_ = !refused.empty();
  if (scene_refused_) ++report_.scene_refusals;
}

PlannerIdleReason PlannerLoop::whyIdle() const {
  if (!have_state_) return PlannerIdleReason::kNoState;
  if (state_.mode == LoopMode::kFault || state_.mode == LoopMode::kDisabled) return PlannerIdleReason::kArmNotReady;
  if (goal_state_ == GoalState::kReached) return PlannerIdleReason::kGoalReached;
  if (goal_state_ != GoalState::kActive) return PlannerIdleReason::kNoGoal;
  if (paused_.load(std::memory_order_acquire)) return PlannerIdleReason::kPaused;
  if (human_stale_) return PlannerIdleReason::kHumanStale;
  if (scene_refused_) return PlannerIdleReason::kSceneRefused;
  return PlannerIdleReason::kNone;
}

void PlannerLoop::planStep(std::int64_t now_ns) {
  Eigen::VectorXd q(dof_), v(dof_);
  for (int j = 0; j < dof_; ++j) {
    q[j] = state_.q_rad[static_cast<std::size_t>(j)];
    v[j] = state_.v_rad_s[static_cast<std::size_t>(j)];
  }
  mppi::JointState x;
  x.t_ns = state_.plan_clock_ns;  // plans live on the torque loop's planned time
  // While the loop follows our plans, plan on from the reference it tracks (replan_start.hpp
  // says why); starting from rest, plan from the measurement with a fresh mean.
  const bool following = publishing_ && state_.mode == LoopMode::kTracking && state_.plan_sequence != 0;
  if (following) {
    const control::StartState start =
        control::chooseStartState(report_.plan, state_.plan_clock_ns, state_.speed_scale, q, v, config_.replan);
    x.q_rad = start.q_rad;
    x.v_rad_s = start.v_rad_s;
  } else {
    if (!publishing_) planner_->reset();
    x.q_rad = q;
    x.v_rad_s = v;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const control::Plan& plan = planner_->optimize(x);
  last_compute_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  planner_->budgetNextStep(last_compute_s_);
  report_.plan = plan;
  // A plan heading into contact within the guard's window (the person as seen or as predicted)
  // goes out as the fastest stop on the arm's path instead, and the planner goes on from that
  // stop. When the stop touches too (a forearm sweeping into the arm where it would stand), the
  // one of the two that touches less deeply goes out, counted as both touching.
  if (const mppi::ContactVerdict v = guard_.check(report_.plan, obstacles_); v.into_contact) {
    const auto dof = static_cast<std::size_t>(dof_);
    static_cast<void>(control::brakePlan(brake_, x.t_ns, {x.q_rad.data(), dof}, {x.v_rad_s.data(), dof},
                                         brake_a_max_rad_s2_, config_.planner.dt_s, config_.planner.horizon));
    const mppi::ContactVerdict b = guard_.check(brake_, obstacles_);
    if (b.into_contact) {
      ++report_.contact_both_touch;
      report_.contact_both_touch_depth_m = std::max(v.least_clearance_m, b.least_clearance_m);
    }
    if (!b.into_contact || b.least_clearance_m >= v.least_clearance_m) {
      report_.plan = brake_;
      planner_->adoptControls(report_.plan);
      ++report_.contact_brakes;
      report_.contact_brake_depth_m = v.least_clearance_m;
      report_.contact_brake_at_s = v.least_at_s;
    } else {
      ++report_.contact_brakes_worse;
    }
  }
  report_.plan.sequence = next_sequence_++;
  report_.plan_state_ns = state_.t_ns;
  PlannerCommand& out = ports_.link.commands.writerSlot();
  out.kind = PlannerCommand::Kind::kFollow;
  out.plan = report_.plan;
  injectFault(out.plan);  // into the copy: the planner's own state stays sound
  ports_.link.commands.publishFromWriter();
  publishing_ = true;

  planner_->reportStep(report_);
  report_.compute_time_s = last_compute_s_;
  sampleRollouts(now_ns, x);
}

void PlannerLoop::sampleRollouts(std::int64_t now_ns, const mppi::JointState& x0) {
  const double rate_hz = config_.lcm.rollouts_rate_hz;
  if (ports_.rollouts_out == nullptr || rate_hz <= 0.0 || now_ns < next_rollouts_ns_) return;
  next_rollouts_ns_ = now_ns + static_cast<std::int64_t>(1e9 / rate_hz);
  // Filled in place: the sample is large, and the planner reads its own buffers only.
  RolloutSample& out = ports_.rollouts_out->writerSlot();
  if (!planner_->sampleRollouts(x0, out)) return;
  out.plan_sequence = report_.plan.sequence;
  out.state_ns = state_.t_ns;
  ports_.rollouts_out->publishFromWriter();
}

void PlannerLoop::injectFault(control::Plan& plan) const {
  const FaultInjection& f = config_.fault_injection;
  const auto step = static_cast<std::int64_t>(plan.sequence);
  if (step < f.at_plan) return;
  switch (f.planner) {
    case PlannerFault::kNone: break;
    case PlannerFault::kStall:
      if (step == f.at_plan) std::this_thread::sleep_for(f.stall);
      break;
    case PlannerFault::kCrash: throw std::runtime_error("injected crash (fault_injection.planner: crash)");
    case PlannerFault::kNanPlan: plan.a_rad_s2[0][0] = std::numeric_limits<double>::quiet_NaN(); break;
    case PlannerFault::kBlind: break;  // in assembleObstacles
  }
}

void PlannerLoop::stopPublishing() {
  if (!publishing_) return;
  PlannerCommand& out = ports_.link.commands.writerSlot();
  out.kind = PlannerCommand::Kind::kStop;
  out.plan.sequence = next_sequence_++;
  ports_.link.commands.publishFromWriter();
  publishing_ = false;
}

void PlannerLoop::updateGoalProgress(std::int64_t now_ns) {
  if (!have_state_) return;
  Eigen::VectorXd q(dof_);
  double speed2 = 0.0;
  for (int j = 0; j < dof_; ++j) {
    q[j] = state_.q_rad[static_cast<std::size_t>(j)];
    speed2 += state_.v_rad_s[static_cast<std::size_t>(j)] * state_.v_rad_s[static_cast<std::size_t>(j)];
  }
  const mppi::Clearance c = probe_.evaluate(q, obstacles_);
  report_.measured_min_clearance_m = c.scene_m;
  if (!hasGoal()) return;
  const Eigen::Isometry3d& X = probe_.X_world_tcp();
  goal_position_error_m_ = (X.translation() - planner_goal_.p_world_tcp).norm();
  bool within = false;
  if (goal_.joint_goal) {
    goal_orientation_error_rad_ = -1.0;
    within = true;
    for (int j = 0; j < dof_; ++j)
      within = within && std::abs(q[j] - goal_.q_rad[static_cast<std::size_t>(j)]) <= goal_.joint_tolerance_rad;
  } else {
    goal_orientation_error_rad_ =
        Eigen::AngleAxisd(planner_goal_.R_world_tcp->toRotationMatrix().transpose() * X.linear()).angle();
    within = goal_position_error_m_ <= goal_.position_tolerance_m &&
             goal_orientation_error_rad_ <= goal_.orientation_tolerance_rad;
  }
  if (goal_state_ != GoalState::kActive) return;
  if (!within || std::sqrt(speed2) > config_.goals.settle_speed_rad_s) {
    settled_since_ns_ = -1;
    return;
  }
  if (settled_since_ns_ < 0) settled_since_ns_ = now_ns;
  if (now_ns - settled_since_ns_ >= std::chrono::nanoseconds(config_.goals.settle_time).count()) {
    goal_state_ = GoalState::kReached;
    ++goals_reached_;
  }
}

void PlannerLoop::publishReport(std::int64_t now_ns) {
  report_.iteration = iteration_;
  report_.t_ns = now_ns;
  report_.goal_id = hasGoal() ? goal_.goal_id : -1;
  report_.goal_state = goal_state_;
  report_.goals_reached = goals_reached_;
  report_.goal_position_error_m = hasGoal() ? goal_position_error_m_ : -1.0;
  report_.goal_orientation_error_rad = hasGoal() ? goal_orientation_error_rad_ : -1.0;
  ports_.reports_out.writeFromWriter(report_);
}

}  // namespace cosmik::daemon
