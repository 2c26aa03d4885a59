#include "daemon/torque_loop/torque_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "planner/control/brake_plan.hpp"

namespace cosmik::daemon {
namespace {

bool finite3(double a, double b, double c) { return std::isfinite(a) && std::isfinite(b) && std::isfinite(c); }

/// Cycles the momentum observer may miss (skipped cycles) and still go on integrating.
constexpr std::int64_t kObserverMaxGapPeriods = 3;

/// How long the pace's rate of change takes to go from 0 to its largest value (monitorSeparation). [s]
constexpr double kPaceRateRamp_s = 0.03;

/// Each joint's a_max, checked > 0 by the constructor's body (the plausibility check's bound
/// uses it, and is built before that body runs). [rad/s^2]
std::vector<double> accelerationLimits(const model::RobotModel& model) {
  std::vector<double> a;
  for (const model::Joint& j : model.joints) a.push_back(j.limits.a_max_rad_s2 > 0 ? j.limits.a_max_rad_s2 : 1.0);
  return a;
}

/// Clamps `x` into [lo, hi]; returns true when it had to.
bool clampInPlace(double& x, double lo, double hi) {
  if (x < lo) {
    x = lo;
    return true;
  }
  if (x > hi) {
    x = hi;
    return true;
  }
  return false;
}

}  // namespace

TorqueLoop::TorqueLoop(const model::RobotDescription& robot, const control::FollowerGains& gains,
                       const TorqueLoopConfig& config, TorqueLoopPorts ports)
    : model_(robot.model),
      separation_(robot, config.speed_separation),
      n_(robot.model.dof()),
      config_(config),
      io_(ports.io),
      planner_(ports.planner),
      humans_(ports.humans),
      telemetry_(ports.telemetry),
      follower_(robot.model),
      gains_(gains),
      contact_(robot.model, config.contact),
      plausibility_(config.plausibility, accelerationLimits(robot.model)),
      ws_(robot.model.dof()) {
  const model::RobotModel& model = robot.model;
  if (n_ <= 0 || n_ > arm::kMaxJoints || n_ > control::kPlanMaxDof)
    throw std::invalid_argument("TorqueLoop: robot has " + std::to_string(n_) + " joints, supported 1.." +
                                std::to_string(arm::kMaxJoints));
  if (io_.dof() != n_)
    throw std::invalid_argument("TorqueLoop: arm has " + std::to_string(io_.dof()) + " joints, model " +
                                std::to_string(n_));
  if (config.period.count() <= 0) throw std::invalid_argument("TorqueLoop: period must be > 0");
  if (config.q_clamp_margin_rad < 0 || config.q_fault_margin_rad < 0 || config.v_fault_fraction < 0 ||
      config.tau_fault_fraction < 0)
    throw std::invalid_argument("TorqueLoop: limit margins must be >= 0");
  if (!(config.stop_accel_fraction > 0 && config.stop_accel_fraction <= 1))
    throw std::invalid_argument("TorqueLoop: stop_accel_fraction must be in (0, 1]");
  if (config.missed_reply_limit == 0) throw std::invalid_argument("TorqueLoop: missed_reply_limit must be >= 1");
  for (int j = 0; j < n_; ++j) {
    const model::JointLimits& l = model.joints[static_cast<std::size_t>(j)].limits;
    if (!(l.v_max_rad_s > 0 && l.a_max_rad_s2 > 0 && l.tau_max_Nm > 0 && l.q_max_rad > l.q_min_rad))
      throw std::invalid_argument("TorqueLoop: joint " + model.joints[static_cast<std::size_t>(j)].name +
                                  " needs q_min < q_max and v_max, a_max, tau_max > 0");
    if (l.q_max_rad - l.q_min_rad <= 2 * config.q_clamp_margin_rad)
      throw std::invalid_argument("TorqueLoop: q_clamp_margin_rad leaves no range on joint " +
                                  model.joints[static_cast<std::size_t>(j)].name);
    q_min_[j] = l.q_min_rad;
    q_max_[j] = l.q_max_rad;
    v_max_[j] = l.v_max_rad_s;
    a_max_[j] = l.a_max_rad_s2;
    tau_max_[j] = l.tau_max_Nm;
    stop_a_max_[j] = config.stop_accel_fraction * l.a_max_rad_s2;
  }
  for (Eigen::VectorXd* x : {&q_, &v_, &tau_meas_, &hold_q_, &q_ref_, &v_ref_, &a_ref_, &tau_ff_, &tau_, &v_path_})
    x->setZero(n_);
}

void TorqueLoop::cycle(std::int64_t t_ns) noexcept {
  exchangeAndReadFeedback(t_ns);
  advancePlanClock();
  publishState();
  readPlannerCommand();
  readHumans();
  checkFaults();
  checkStaleness();
  detectContact();
  updateMode();
  computeReference();
  monitorSeparation();
  scaleReference();
  limitReference();
  closeLaw();
  buildCommand();
  pushTelemetry();
}

// ---- steps --------------------------------------------------------------------------------------

void TorqueLoop::exchangeAndReadFeedback(std::int64_t t_ns) noexcept {
  t_ns_ = t_ns;
  events_ = kEventNone;
  // steady_clock and MonotonicClock both read CLOCK_MONOTONIC (libstdc++ on Linux).
  const auto deadline = std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::nanoseconds(t_ns) + config_.reply_budget));
  exchange_ok_ = io_.exchange(command_, feedback_, deadline);
  health_ = io_.health();
  if (exchange_ok_) {
    failed_exchanges_in_row_ = 0;
  } else {
    ++counters_.failed_exchanges;
    ++failed_exchanges_in_row_;
  }
  feedback_valid_ = exchange_ok_;
  for (int j = 0; j < n_; ++j) {
    const bool fresh = exchange_ok_ && feedback_.fresh[j];
    const bool finite = finite3(feedback_.q_rad[j], feedback_.v_rad_s[j], feedback_.tau_Nm[j]);
    if (fresh) {
      missed_in_row_[j] = 0;
    } else {
      ++missed_in_row_[j];
      ++counters_.missed_replies;
      events_ |= kEventMissedReply;
    }
    if (fresh && finite) {
      q_[j] = feedback_.q_rad[j];
      v_[j] = feedback_.v_rad_s[j];
      tau_meas_[j] = feedback_.tau_Nm[j];
    }
    joint_lost_[j] = !fresh || !finite || feedback_.fault[j];
    if (!fresh || !finite) feedback_valid_ = false;
  }
  if (feedback_valid_) have_feedback_ = true;
}

void TorqueLoop::advancePlanClock() noexcept {
  if (clock_wall_ns_ == 0) {
    plan_clock_ns_ = t_ns_;
  } else {
    const double pace = mode_ == LoopMode::kTracking ? speed_scale_ : 1.0;
    plan_clock_ns_ += pace == 1.0 ? t_ns_ - clock_wall_ns_ : std::llround(pace * static_cast<double>(t_ns_ - clock_wall_ns_));
  }
  clock_wall_ns_ = t_ns_;
}

void TorqueLoop::publishState() noexcept {
  RobotStateSample& s = planner_.states.writerSlot();
  s.t_ns = t_ns_;
  s.dof = n_;
  s.valid = have_feedback_;
  s.mode = mode_;
  s.plan_sequence = mode_ == LoopMode::kTracking ? plan_.sequence : 0;
  s.plan_clock_ns = plan_clock_ns_;
  s.speed_scale = speed_scale_;
  for (int j = 0; j < n_; ++j) {
    s.q_rad[j] = q_[j];
    s.v_rad_s[j] = v_[j];
    s.tau_Nm[j] = tau_meas_[j];
  }
  planner_.states.publishFromWriter();
}

void TorqueLoop::readPlannerCommand() noexcept {
  const PlannerCommand* c = planner_.commands.tryReadFromReader();
  if (c == nullptr || c->plan.sequence == 0 || c->plan.sequence == last_seen_sequence_) return;
  last_seen_sequence_ = c->plan.sequence;
  if (c->kind == PlannerCommand::Kind::kStop) {
    if (mode_ == LoopMode::kTracking) enterStopping();
    stopped_on_sequence_ = std::max(stopped_on_sequence_, c->plan.sequence);
    return;
  }
  const control::Plan* p = &c->plan;
  // After a fault the loop takes no plan until it is put back into hold.
  if (mode_ == LoopMode::kFault || mode_ == LoopMode::kDisabled) return;
  PlanRejectReason reason = validatePlan(*p);
  // A plan the loop will follow from its start (updateMode) is not judged by its sample now.
  if (reason == PlanRejectReason::kNone && !retimable(*p) && !nearState(*p)) reason = PlanRejectReason::kFarFromState;
  if (reason != PlanRejectReason::kNone) {
    ++counters_.rejected_plans;
    last_reject_ = reason;
    events_ |= kEventPlanRejected;
    return;
  }
  plan_ = *p;
  plan_accepted_ = true;
  events_ |= kEventPlanAdopted;
}

void TorqueLoop::readHumans() noexcept {
  if (const HumanFrame* h = humans_.tryReadFromReader(); h != nullptr && h->receive_ns != 0) separation_.setHumans(*h);
}

void TorqueLoop::checkFaults() noexcept {
  if (mode_ == LoopMode::kFault || mode_ == LoopMode::kDisabled) return;
  if (failed_exchanges_in_row_ >= config_.missed_reply_limit) return enterFault(FaultReason::kExchangeFailed, -1);
  if (health_.bus_off) return enterFault(FaultReason::kBusOff, -1);
  // Two masters command the motors in turn: neither controls the arm. Stop while we still can.
  if (health_.second_master_joint >= 0) return enterFault(FaultReason::kSecondMaster, health_.second_master_joint);
  for (int j = 0; j < n_; ++j)
    if (feedback_.fault[j]) return enterFault(FaultReason::kMotorFault, j);
  for (int j = 0; j < n_; ++j)
    if (std::max(missed_in_row_[j], feedback_.consecutive_missed[j]) >= config_.missed_reply_limit)
      return enterFault(FaultReason::kMissedReplies, j);
  // Encoders that jump, freeze, or start elsewhere than the arm was left (feedback_plausibility.hpp),
  // judged against the reference sent in the previous cycle, which this feedback answers.
  if (exchange_ok_) {
    const std::span<const double> sent =
        reference_active_ ? std::span<const double>(q_ref_.data(), static_cast<std::size_t>(n_)) : std::span<const double>();
    if (const PlausibilityFault f = plausibility_.check(t_ns_, feedback_, sent); f.any()) return enterFault(f.reason, f.joint);
  }
  for (int j = 0; j < n_; ++j) {
    if (!(exchange_ok_ && feedback_.fresh[j])) continue;
    if (!finite3(feedback_.q_rad[j], feedback_.v_rad_s[j], feedback_.tau_Nm[j]))
      return enterFault(FaultReason::kNonFiniteFeedback, j);
    const double q = feedback_.q_rad[j];
    if (q < q_min_[j] - config_.q_fault_margin_rad || q > q_max_[j] + config_.q_fault_margin_rad)
      return enterFault(FaultReason::kPositionLimit, j);
    if (std::abs(feedback_.v_rad_s[j]) > (1.0 + config_.v_fault_fraction) * v_max_[j])
      return enterFault(FaultReason::kVelocityLimit, j);
    if (std::abs(feedback_.tau_Nm[j]) > (1.0 + config_.tau_fault_fraction) * tau_max_[j])
      return enterFault(FaultReason::kTorqueLimit, j);
  }
}

void TorqueLoop::checkStaleness() noexcept {
  if (mode_ != LoopMode::kTracking) return;
  if (planStale(plan_)) {
    ++counters_.stale_plans;
    events_ |= kEventPlanStale;
    enterStopping();
  } else if (!heartbeatFresh()) {
    ++counters_.heartbeat_losses;
    events_ |= kEventHeartbeatLost;
    enterStopping();
  }
}

void TorqueLoop::detectContact() noexcept {
  // The observer runs while the loop drives the arm; before (brakes, disabled motors) and after
  // a fault the torque it sees is not what moves the arm.
  const bool driving = (mode_ == LoopMode::kHold && hold_latched_) || mode_ == LoopMode::kTracking ||
                       mode_ == LoopMode::kStopping;
  if (!driving || !feedback_valid_) {
    observing_ = false;
    driving_since_ns_ = -1;
    return;
  }
  if (driving_since_ns_ < 0) driving_since_ns_ = t_ns_;
  // After cycles were skipped (the thread held off the CPU) the torque that acted in between is
  // unknown, and the arm's controllers catch up for a while: the observer starts over after the
  // settle time rather than integrate a guess.
  const std::int64_t since_ns = t_ns_ - observed_at_ns_;
  if (observing_ && since_ns > kObserverMaxGapPeriods * config_.period.count()) {
    observing_ = false;
    driving_since_ns_ = t_ns_;
  }
  observed_at_ns_ = t_ns_;
  if (!observing_) {
    if (t_ns_ - driving_since_ns_ < config_.contact.settle_ns) return;
    contact_.reset(q_, v_);
    observing_ = true;
    return;
  }
  const ContactVerdict v = contact_.update(q_, v_, tau_meas_, static_cast<double>(since_ns) * 1e-9);
  if (!v.contact() || contact_latched_) return;
  contact_latched_ = true;
  contact_joint_ = v.joint;
  contact_torque_Nm_ = v.torque_Nm;
  fault_reason_ = FaultReason::kContact;
  fault_joint_ = v.joint;
  ++counters_.contacts;
  events_ |= kEventContact;
  // No plan from before the contact is followed again, and none at all until it is cleared.
  stopped_on_sequence_ = std::max({stopped_on_sequence_, plan_.sequence, last_seen_sequence_});
  plan_accepted_ = false;
  enterHold(q_);  // stop where the arm is; the yield reaction gives up the hold (computeReference)
}

void TorqueLoop::updateMode() noexcept {
  if (disable_request_.exchange(false, std::memory_order_acq_rel)) disable_pending_ = true;
  if (clear_contact_request_.exchange(false, std::memory_order_acq_rel) && contact_latched_) {
    contact_latched_ = false;
    contact_joint_ = -1;
    if (fault_reason_ == FaultReason::kContact) {
      fault_reason_ = FaultReason::kNone;
      fault_joint_ = -1;
    }
    if (mode_ == LoopMode::kHold && feedback_valid_) enterHold(q_);
  }
  if (hold_request_.exchange(false, std::memory_order_acq_rel) && mode_ == LoopMode::kDisabled && feedback_valid_) {
    fault_reason_ = FaultReason::kNone;
    fault_joint_ = -1;
    disable_pending_ = false;
    plausibility_.reset();
    enterHold(q_);
  }
  switch (mode_) {
    case LoopMode::kHold:
      if (!hold_latched_) {
        if (!feedback_valid_) break;
        enterHold(q_);
      }
      if (disable_pending_) {
        if (armAtRest() || t_ns_ - hold_since_ns_ >= config_.disable_settle_timeout.count()) {
          disable_pending_ = false;
          setMode(LoopMode::kDisabled);
        }
      } else if (!contact_latched_ && plan_accepted_ && plan_.sequence > stopped_on_sequence_ && !planStale(plan_) &&
                 heartbeatFresh()) {
        // A re-timed plan starts at the measured q (retimable checked it): no sample needed.
        if (retimable(plan_)) {
          plan_.t_start_ns = plan_clock_ns_;
          ++counters_.retimed_plans;
          setMode(LoopMode::kTracking);
        } else if (nearState(plan_)) {
          setMode(LoopMode::kTracking);
        }
      }
      break;
    case LoopMode::kTracking:
      if (disable_pending_) enterStopping();
      break;
    case LoopMode::kStopping:
      // A pending disable waits in kHold until the measured arm has settled as well.
      if (plan_clock_ns_ >= stop_rest_at_ns_) {
        const control::PlanSample rest = control::samplePlan(stop_plan_, stop_rest_at_ns_);
        for (int j = 0; j < n_; ++j) hold_q_[j] = rest.q_rad[j];
        enterHold(hold_q_);
      }
      break;
    case LoopMode::kFault:
      if (t_ns_ - fault_start_ns_ >= config_.fault_damping_time.count()) setMode(LoopMode::kDisabled);
      break;
    case LoopMode::kDisabled:
      break;
  }
}

void TorqueLoop::computeReference() noexcept {
  reference_active_ = false;
  v_path_.setZero();
  const control::Plan* followed = nullptr;
  switch (mode_) {
    case LoopMode::kTracking: followed = &plan_; break;
    case LoopMode::kStopping: followed = &stop_plan_; break;
    case LoopMode::kHold:
      // Yielding after a contact: gravity compensation and damping only (buildCommand).
      if (!hold_latched_ || (contact_latched_ && config_.contact.reaction == ContactReaction::kYield)) break;
      q_ref_ = hold_q_;
      v_ref_.setZero();
      a_ref_.setZero();
      reference_active_ = true;
      break;
    case LoopMode::kFault:
    case LoopMode::kDisabled:
      break;
  }
  if (followed != nullptr) {
    const control::PlanReference& r = follower_.reference(
        *followed, plan_clock_ns_,
        mode_ == LoopMode::kTracking ? config_.reference_timing : control::ReferenceTiming::kContinuous);
    q_ref_ = r.q_ref_rad;
    v_ref_ = r.v_ref_rad_s;
    a_ref_ = r.a_ref_rad_s2;
    tau_ff_ = r.tau_ff_Nm;
    reference_active_ = true;
    if (mode_ == LoopMode::kTracking) v_path_ = v_ref_;
  }
}

void TorqueLoop::monitorSeparation() noexcept {
  const SeparationReading& r = separation_.evaluate(q_, v_, v_path_, t_ns_);
  // The pace follows what the limits allow: down no faster than each joint's stopping
  // deceleration allows along the path (ds/dt |v*_j| <= stop_a_max_j), up within resume_time_s.
  const double dt_s = static_cast<double>(config_.period.count()) * 1e-9;
  double down_limit = std::numeric_limits<double>::infinity();
  for (int j = 0; j < n_; ++j)
    if (std::abs(v_path_[j]) > 1e-9) down_limit = std::min(down_limit, stop_a_max_[j] / std::abs(v_path_[j]));
  const double up_limit = std::min(1.0 / separation_.config().resume_time_s, down_limit);
  const double previous = speed_scale_;
  const double target = std::clamp(r.allowed_scale, 0.0, 1.0);
  if (!std::isfinite(down_limit)) {
    // Nothing moves along the path: the pace changes no reference.
    speed_scale_ = std::clamp(target, 0.0, previous + up_limit * dt_s);
    speed_scale_rate_ = 0.0;
  } else {
    // The pace's rate changes over kPaceRateRamp_s, not at once: a jump in it is a step in the
    // reference's acceleration (a = s^2 a* + ds/dt v*), which the joints answer with a jolt.
    const double jerk = down_limit / kPaceRateRamp_s;
    const double error = target - previous;
    const double reach = std::sqrt(2.0 * jerk * std::abs(error));  // the fastest rate that still ends at the target
    const double wanted = error < 0.0 ? -std::min(reach, down_limit) : std::min(reach, up_limit);
    speed_scale_rate_ = std::clamp(wanted, speed_scale_rate_ - jerk * dt_s, speed_scale_rate_ + jerk * dt_s);
    speed_scale_ = std::clamp(previous + speed_scale_rate_ * dt_s, 0.0, 1.0);
    if (speed_scale_ == 0.0 || speed_scale_ == 1.0) speed_scale_rate_ = (speed_scale_ - previous) / dt_s;
  }
  if (speed_scale_ < 1.0 && mode_ == LoopMode::kTracking) {
    ++counters_.scaled_cycles;
    events_ |= kEventSpeedScaled;
  }
}

void TorqueLoop::scaleReference() noexcept {
  reference_scaled_ = false;
  if (mode_ != LoopMode::kTracking || (speed_scale_ == 1.0 && speed_scale_rate_ == 0.0)) return;
  const double s = speed_scale_;
  for (int j = 0; j < n_; ++j) {
    a_ref_[j] = s * s * a_ref_[j] + speed_scale_rate_ * v_path_[j];
    v_ref_[j] = s * v_path_[j];
  }
  reference_scaled_ = true;
}

void TorqueLoop::limitReference() noexcept {
  reference_clamped_ = false;
  if (!reference_active_) return;
  std::uint64_t clamps = 0;
  for (int j = 0; j < n_; ++j) {
    const double lo = q_min_[j] + config_.q_clamp_margin_rad;
    const double hi = q_max_[j] - config_.q_clamp_margin_rad;
    if (clampInPlace(q_ref_[j], lo, hi)) {
      ++clamps;
      // At the limit the reference must not keep pushing outwards.
      if (q_ref_[j] >= hi) {
        v_ref_[j] = std::min(v_ref_[j], 0.0);
        a_ref_[j] = std::min(a_ref_[j], 0.0);
      } else {
        v_ref_[j] = std::max(v_ref_[j], 0.0);
        a_ref_[j] = std::max(a_ref_[j], 0.0);
      }
    }
    if (clampInPlace(v_ref_[j], -v_max_[j], v_max_[j])) ++clamps;
  }
  reference_clamped_ = clamps > 0;
  // The follower's feed-forward is RNEA of the plan's own reference; a hold has none yet.
  if (mode_ == LoopMode::kHold || reference_clamped_ || reference_scaled_)
    model::inverseDynamics(model_, q_ref_, v_ref_, a_ref_, tau_ff_, ws_);
  if (clamps > 0) {
    counters_.clamps += clamps;
    events_ |= kEventClamped;
  }
}

void TorqueLoop::closeLaw() noexcept {
  if (!reference_active_) return;
  std::uint64_t clamps = 0;
  for (int j = 0; j < n_; ++j) {
    tau_[j] = tau_ff_[j] + gains_.kp_Nm_rad[j] * (q_ref_[j] - q_[j]) + gains_.kd_Nms_rad[j] * (v_ref_[j] - v_[j]);
    if (config_.pd_location == PdLocation::kHost) {
      if (clampInPlace(tau_[j], -tau_max_[j], tau_max_[j])) ++clamps;
    } else {
      if (clampInPlace(tau_ff_[j], -tau_max_[j], tau_max_[j])) ++clamps;
      clampInPlace(tau_[j], -tau_max_[j], tau_max_[j]);  // the motor saturates the same way
    }
  }
  if (clamps > 0) {
    counters_.clamps += clamps;
    events_ |= kEventClamped;
  }
}

void TorqueLoop::buildCommand() noexcept {
  if (mode_ == LoopMode::kFault) return buildDampingCommand();
  // Enabled motors before the first complete feedback (no hold yet): damping only, never a free
  // arm; disabled motors get nothing.
  if (!reference_active_) return mode_ == LoopMode::kDisabled ? buildZeroCommand() : buildDampingCommand();
  const bool host = config_.pd_location == PdLocation::kHost;
  bool finite = true;
  for (int j = 0; j < n_; ++j) {
    command_.q_rad[j] = q_ref_[j];
    command_.v_rad_s[j] = v_ref_[j];
    command_.kp_Nm_rad[j] = host ? 0.0 : gains_.kp_Nm_rad[j];
    command_.kd_Nms_rad[j] = host ? 0.0 : gains_.kd_Nms_rad[j];
    command_.tau_ff_Nm[j] = host ? tau_[j] : tau_ff_[j];
    finite = finite && finite3(command_.q_rad[j], command_.v_rad_s[j], command_.tau_ff_Nm[j]);
  }
  // Inputs are checked, so this cannot happen; if it does, nothing non-finite leaves the host.
  if (!finite) {
    enterFault(FaultReason::kNonFiniteCommand, -1);
    buildDampingCommand();
  }
}

void TorqueLoop::pushTelemetry() noexcept {
  ++counters_.cycles;
  TelemetrySample& s = sample_;
  s.t_ns = t_ns_;
  s.mode = mode_;
  s.fault_reason = fault_reason_;
  s.fault_joint = static_cast<std::int8_t>(fault_joint_);
  s.last_reject_reason = last_reject_;
  s.events = events_;
  s.dof = n_;
  s.pose_known = have_feedback_;
  for (int j = 0; j < n_; ++j) {
    s.q_rad[j] = q_[j];
    s.v_rad_s[j] = v_[j];
    s.tau_measured_Nm[j] = tau_meas_[j];
    s.tau_cmd_Nm[j] = tau_[j];
    s.q_ref_rad[j] = reference_active_ ? q_ref_[j] : 0.0;
    s.v_ref_rad_s[j] = reference_active_ ? v_ref_[j] : 0.0;
    s.a_ref_rad_s2[j] = reference_active_ ? a_ref_[j] : 0.0;
  }
  const bool tracking = mode_ == LoopMode::kTracking;
  s.plan_sequence = tracking ? plan_.sequence : 0;
  s.plan_age_s = tracking ? plan_.secondsInto(plan_clock_ns_) : 0.0;
  const SeparationReading& r = separation_.reading();
  s.safety.separation_m = r.separation_m;
  s.safety.protective_separation_m = r.protective_separation_m;
  s.safety.approach_speed_m_s = r.approach_speed_m_s;
  s.safety.near_person_speed_m_s = r.near_person_speed_m_s;
  s.safety.speed_scale = speed_scale_;
  const Eigen::VectorXd& r_ext = contact_.externalTorque();
  for (int j = 0; j < n_; ++j) s.safety.external_torque_Nm[j] = r_ext[j];
  s.safety.contact_joint = static_cast<std::int8_t>(contact_joint_);
  s.safety.contact_torque_Nm = contact_latched_ ? contact_torque_Nm_ : 0.0;
  s.counters = counters_;
  static_cast<void>(telemetry_.tryPush(s));  // a full ring counts the drop itself
  fault_mirror_.store(fault_reason_, std::memory_order_release);
  fault_joint_mirror_.store(fault_joint_, std::memory_order_release);
  mode_mirror_.store(mode_, std::memory_order_release);
  cycles_mirror_.store(counters_.cycles, std::memory_order_release);
}

// ---- internals ------------------------------------------------------------------------------------

PlanRejectReason TorqueLoop::validatePlan(const control::Plan& plan) const noexcept {
  if (plan.dof != n_) return PlanRejectReason::kWrongDof;
  if (plan.stages < 1 || plan.stages > control::kPlanMaxStages || !(plan.dt_s > 0) || !std::isfinite(plan.dt_s) ||
      plan.t_start_ns <= 0)
    return PlanRejectReason::kBadTiming;
  for (int j = 0; j < n_; ++j)
    if (!std::isfinite(plan.q0_rad[j]) || !std::isfinite(plan.v0_rad_s[j])) return PlanRejectReason::kNonFinite;
  for (int i = 0; i < plan.stages; ++i)
    for (int j = 0; j < n_; ++j)
      if (!std::isfinite(plan.a_rad_s2[static_cast<std::size_t>(i)][j])) return PlanRejectReason::kNonFinite;
  // Finite but absurd values would overflow the dynamics; no sane plan comes near these bounds.
  for (int j = 0; j < n_; ++j)
    if (std::abs(plan.v0_rad_s[j]) > 2.0 * v_max_[j]) return PlanRejectReason::kOutOfRange;
  for (int i = 0; i < plan.stages; ++i)
    for (int j = 0; j < n_; ++j)
      if (std::abs(plan.a_rad_s2[static_cast<std::size_t>(i)][j]) > 10.0 * a_max_[j]) return PlanRejectReason::kOutOfRange;
  return PlanRejectReason::kNone;
}

bool TorqueLoop::planStale(const control::Plan& plan) const noexcept {
  const double age_s = plan.secondsInto(plan_clock_ns_);
  if (age_s > plan.duration_s()) return true;
  const double max_age_s = std::chrono::duration<double>(config_.max_plan_age).count();
  return max_age_s > 0 && age_s > max_age_s;
}

// From rest where the plan starts, a plan is followed from its start: the same path, delayed by
// its age, and a reference without a step. Sampled at its age instead, a late plan would begin
// up to max_plan_deviation away and at speed, a step the joints' PD answers with an overshoot.
// The delay is bounded (max_retime): the capsules the plan was checked against age with it. A
// stale plan is never re-timed, which would make it young again.
bool TorqueLoop::retimable(const control::Plan& plan) const noexcept {
  if (mode_ != LoopMode::kHold || !hold_latched_ || !armAtRest() || planStale(plan)) return false;
  if (!(plan.secondsInto(plan_clock_ns_) <= std::chrono::duration<double>(config_.max_retime).count())) return false;
  for (int j = 0; j < n_; ++j)
    if (!(std::abs(plan.q0_rad[j] - q_[j]) <= config_.max_plan_deviation_rad) ||
        !(std::abs(plan.v0_rad_s[j]) <= config_.rest_speed_rad_s))
      return false;
  return true;
}

bool TorqueLoop::nearState(const control::Plan& plan) const noexcept {
  const control::PlanSample s = control::samplePlan(plan, plan_clock_ns_);
  for (int j = 0; j < n_; ++j)
    if (!(std::abs(s.q_rad[j] - q_[j]) <= config_.max_plan_deviation_rad)) return false;
  return true;
}

bool TorqueLoop::armAtRest() const noexcept {
  for (int j = 0; j < n_; ++j)
    if (!(std::abs(v_[j]) <= config_.rest_speed_rad_s)) return false;
  return true;
}

bool TorqueLoop::heartbeatFresh() const noexcept {
  const std::int64_t last = planner_.heartbeat.lastBeatNs();
  return last != PlannerHeartbeat::kNever && t_ns_ - last <= config_.heartbeat_timeout.count();
}

void TorqueLoop::setMode(LoopMode mode) noexcept {
  if (mode != mode_) events_ |= kEventModeChanged;
  mode_ = mode;
}

void TorqueLoop::enterHold(const Eigen::VectorXd& q_hold_rad) noexcept {
  for (int j = 0; j < n_; ++j)
    hold_q_[j] = std::clamp(q_hold_rad[j], q_min_[j] + config_.q_clamp_margin_rad, q_max_[j] - config_.q_clamp_margin_rad);
  hold_latched_ = true;
  if (mode_ != LoopMode::kHold) hold_since_ns_ = t_ns_;
  setMode(LoopMode::kHold);
}

void TorqueLoop::enterStopping() noexcept {
  // Start the stop from the reference being followed, at its pace, so the command stays continuous.
  control::PlanSample s = control::samplePlan(plan_, plan_clock_ns_);
  for (int j = 0; j < n_; ++j) s.v_rad_s[j] = std::clamp(speed_scale_ * s.v_rad_s[j], -v_max_[j], v_max_[j]);
  const auto dof = static_cast<std::size_t>(n_);
  const int rest_after = control::brakePlan(stop_plan_, plan_clock_ns_, {s.q_rad.data(), dof}, {s.v_rad_s.data(), dof},
                                            {stop_a_max_.data(), dof}, plan_.dt_s, control::kPlanMaxStages);
  stop_plan_.sequence = plan_.sequence;  // with its own start time: never taken for plan_ by the follower
  stop_rest_at_ns_ = plan_clock_ns_ + std::llround(rest_after * plan_.dt_s * 1e9);
  stopped_on_sequence_ = std::max(stopped_on_sequence_, plan_.sequence);
  setMode(LoopMode::kStopping);
}

void TorqueLoop::enterFault(FaultReason reason, int joint) noexcept {
  fault_reason_ = reason;
  fault_joint_ = joint;
  fault_start_ns_ = t_ns_;
  stopped_on_sequence_ = std::max(plan_.sequence, last_seen_sequence_);
  plan_accepted_ = false;
  disable_pending_ = false;
  ++counters_.faults;
  events_ |= kEventFault;
  setMode(LoopMode::kFault);
}

void TorqueLoop::buildDampingCommand() noexcept {
  // Healthy joints: tau = g(q) - kd v, computed here (host PD) or with kd on the motor (motor
  // PD). A joint without a usable reply this cycle gets its damping on the motor (the motor
  // measures its own velocity, the host cannot) and the gravity torque of its last known
  // position: dropping gravity whenever one reply is lost (frame loss) let an elbow fall. Before
  // the first complete feedback q_ is zero for the joints never heard, and the gravity torque
  // of every joint depends on the whole pose: then all joints get motor-side damping only,
  // rather than gravity torque for a pose the arm is not in.
  const bool pose_known = have_feedback_;
  if (pose_known) model::gravityTorque(model_, q_, tau_ff_, ws_);
  const bool host = config_.pd_location == PdLocation::kHost;
  for (int j = 0; j < n_; ++j) {
    const double kd = gains_.kd_Nms_rad[j];
    command_.q_rad[j] = q_[j];
    command_.v_rad_s[j] = 0.0;
    command_.kp_Nm_rad[j] = 0.0;
    // Unknown pose: no gravity torque. The motor saturates what it applies at the joint's limit.
    const double g = pose_known ? std::clamp(tau_ff_[j], -tau_max_[j], tau_max_[j]) : 0.0;
    tau_[j] = std::clamp(g - kd * v_[j], -tau_max_[j], tau_max_[j]);
    const bool kd_on_motor = !pose_known || joint_lost_[j] || !host;
    command_.kd_Nms_rad[j] = kd_on_motor ? kd : 0.0;
    command_.tau_ff_Nm[j] = kd_on_motor ? g : tau_[j];
  }
}

void TorqueLoop::buildZeroCommand() noexcept {
  for (int j = 0; j < n_; ++j) {
    command_.q_rad[j] = q_[j];
    command_.v_rad_s[j] = 0.0;
    command_.kp_Nm_rad[j] = 0.0;
    command_.kd_Nms_rad[j] = 0.0;
    command_.tau_ff_Nm[j] = 0.0;
    tau_[j] = 0.0;
  }
}

}  // namespace cosmik::daemon
