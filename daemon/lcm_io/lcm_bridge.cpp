#include "daemon/lcm_io/lcm_bridge.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/human_keypoints_t.hpp"
#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/rollouts_t.hpp"
#include "cosmik/scene_t.hpp"
#include "cosmik/status_t.hpp"
#include "daemon/inputs/input_validation.hpp"
#include "daemon/inputs/keypoint_capsules.hpp"
#include "daemon/lcm_io/status_codes.hpp"
#include "daemon/log/log.hpp"
#include "lcmtypes/wire_check.hpp"

namespace cosmik::daemon {
namespace {

std::int64_t clockNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

ReceiveTime receiveTime() { return {clockNs(CLOCK_MONOTONIC), clockNs(CLOCK_REALTIME) / 1000}; }

/// LCM strings longer than the type's MAX_STRING_LENGTH are refused by every receiver.
std::string fit(const std::string& s, std::size_t max_chars) { return s.size() <= max_chars ? s : s.substr(0, max_chars); }
/// A path too long for the field as its file name alone (the log line has it whole).
std::string fitPath(const std::string& path, std::size_t max_chars) {
  return path.size() <= max_chars ? path : fit(path.substr(path.find_last_of('/') + 1), max_chars);
}

constexpr std::size_t kPlanTimeWindow = 250;  ///< planning steps in the status percentiles (5 s at 50 Hz)

double percentileOf(std::vector<double> v, double fraction) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(v.size()))) - 1;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

LcmBridge::LcmBridge(const DaemonConfig& config, LcmBridgePorts ports, const lcmtypes::OperatorKey& operator_key)
    : config_(config),
      ports_(ports),
      lcm_(config.lcm.url),
      operator_gate_(config.operator_channel, operator_key),
      human_sources_(config.human),
      body_builder_(config.human.body_model),
      human_scratch_(std::make_unique<HumanFrame>()),
      scene_scratch_(std::make_unique<SceneFrame>()),
      latency_window_(ports.torque_periodic.wakeLatency()),
      black_box_(config.black_box, config.torque_loop.period) {
  if (!lcm_.good()) throw std::runtime_error("LCM: cannot open " + config.lcm.url + " (check the URL and the multicast route)");
  const LcmChannels& ch = config.lcm.channels;
  // A flood must not grow LCM's queues without bound: each subscription keeps the newest few.
  lcm_.subscribe(ch.human_capsules, &LcmBridge::onHumanCapsules, this)->setQueueCapacity(64);
  lcm_.subscribe(ch.human_keypoints, &LcmBridge::onHumanKeypoints, this)->setQueueCapacity(64);
  lcm_.subscribe(ch.scene, &LcmBridge::onScene, this)->setQueueCapacity(8);
  lcm_.subscribe(ch.goal, &LcmBridge::onGoal, this)->setQueueCapacity(8);
  lcm_.subscribe(ch.command, &LcmBridge::onCommand, this)->setQueueCapacity(16);
  plan_times_s_.reserve(kPlanTimeWindow);

  const LcmEndpoint endpoint = parseLcmUrl(config.lcm.url);
  const LcmOrigins origins = resolveOrigins(config.lcm);
  confineLcmReceiveSocket(endpoint, origins);
  foreign_ = std::make_unique<ForeignDatagrams>(endpoint, origins);
  // LCM's receive thread may have taken datagrams before the filter: they are handled (and
  // dropped, unarmed) here; a bounded number, so a flood cannot hold the start.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  for (int i = 0; i < 4096 && lcm_.handleTimeout(0) > 0; ++i) {
  }
  armed_ = true;
  std::string from = "this host";
  for (const std::string& i : config.lcm.accept_interfaces) from += ", interface " + i;
  for (const Ipv4Network& p : config.lcm.accept_peers) from += ", " + p.text;
  logInfo("input", "LCM input from %s only", from.c_str());
}

LcmBridge::~LcmBridge() = default;

void LcmBridge::run() {
  const auto state_period_ns = static_cast<std::int64_t>(1e9 / config_.lcm.robot_state_rate_hz);
  const std::int64_t status_period_ns = std::chrono::nanoseconds(config_.status_period).count();
  while (!stop_.load(std::memory_order_acquire)) {
    lcm_.handleTimeout(1);
    drainForeign();
    const std::int64_t now = clockNs(CLOCK_MONOTONIC);
    drainTelemetry();
    if (now >= next_state_ns_ && have_telemetry_ && latest_.pose_known) {
      publishRobotState();
      next_state_ns_ = std::max(next_state_ns_ + state_period_ns, now);
    }
    if (const PlanReport* r = ports_.reports_in.tryReadFromReader(); r != nullptr && r->iteration != 0) {
      // The planner thread does not log its contact guard either: said here, like refusals.
      if (r->contact_brakes > report_.contact_brakes)
        logRateLimited(LogLevel::kWarning, "planner", "a plan came %.1f cm inside the obstacles %.2f s ahead: braking instead (%llu so far)",
                       -100.0 * r->contact_brake_depth_m, r->contact_brake_at_s, static_cast<unsigned long long>(r->contact_brakes));
      if (r->contact_both_touch > report_.contact_both_touch)
        logRateLimited(LogLevel::kWarning, "planner",
                       "a plan and its brake both touch the person: sent the %s, %.1f cm inside (%llu so far)",
                       r->contact_brakes_worse > report_.contact_brakes_worse ? "plan" : "brake",
                       -100.0 * r->contact_both_touch_depth_m, static_cast<unsigned long long>(r->contact_both_touch));
      report_ = *r;
      have_report_ = true;
      if (report_.plan.sequence != 0 && report_.plan.sequence != last_plan_sequence_) {
        last_plan_sequence_ = report_.plan.sequence;
        publishPlan(report_);
      }
    }
    if (const RolloutSample* s = ports_.rollouts_in.tryReadFromReader(); s != nullptr && s->plan_sequence != 0)
      publishRollouts(*s);
    if (now >= next_latency_window_ns_) {  // loop latency statistics over 1 s windows
      latency_ = latency_window_.sample();
      next_latency_window_ns_ = now + 1'000'000'000;
    }
    if (now >= next_status_ns_) {
      publishStatus();
      next_status_ns_ = std::max(next_status_ns_ + status_period_ns, now);
    }
  }
}

// ---- inputs -------------------------------------------------------------------------------------

void LcmBridge::reject(std::uint64_t& counter, const std::string& channel, const std::string& reason) {
  ++counter;
  last_rejection_ = channel + ": " + reason;
  logRateLimited(LogLevel::kWarning, "input", "rejected %s (%llu so far on this type)", last_rejection_.c_str(),
                 static_cast<unsigned long long>(counter));
}

void LcmBridge::drainForeign() {
  const LcmChannels& ch = config_.lcm.channels;
  for (int i = 0; i < 64; ++i) {  // a flood must not hold the LCM thread
    const std::optional<ForeignDatagram> d = foreign_->next();
    if (!d) return;
    ++rejections_.foreign;
    std::uint64_t* counter = d->channel == ch.goal              ? &rejections_.goals
                             : d->channel == ch.command         ? &rejections_.commands
                             : d->channel == ch.scene           ? &rejections_.scenes
                             : d->channel == ch.human_capsules  ? &rejections_.human_capsules
                             : d->channel == ch.human_keypoints ? &rejections_.human_keypoints
                                                                : nullptr;
    const std::string reason = "from " + d->from + ": " + d->why;
    if (counter != nullptr) {
      reject(*counter, d->channel, reason);
    } else {
      last_rejection_ = (d->channel.empty() ? std::string("a datagram") : d->channel) + ": " + reason;
      logRateLimited(LogLevel::kWarning, "input", "refused %s (%llu foreign so far)", last_rejection_.c_str(),
                     static_cast<unsigned long long>(rejections_.foreign));
    }
  }
}

namespace {

std::string unknownSource(const std::string& source) {
  return "source: '" + source + "' is not in human.sources";
}

}  // namespace

std::string LcmBridge::admitHuman(human_capsules_t& caps, ReceiveTime now, bool& follow) {
  const int source = human_sources_.find(caps.source);
  if (source < 0) return unknownSource(caps.source);
  caps.utime = saturatingSub(caps.utime, human_sources_.source(source).clock_offset.count());  // onto this host's clock
  if (std::string e = checkHumanCapsules(caps, config_.human, now, *human_scratch_); !e.empty()) return e;
  if (std::string e = human_sources_.accept(source, caps.utime, caps.sequence, human_scratch_->capture_ns); !e.empty()) return e;
  follow = human_sources_.follow(source, now.monotonic_ns);
  return "";
}

void LcmBridge::onHumanCapsules(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  if (!armed_) return;
  const ReceiveTime now = receiveTime();
  human_capsules_t msg;
  if (const auto w = lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), msg); !w.ok) {
    ++rejections_.undecodable;
    return reject(rejections_.human_capsules, channel, w.reason);
  }
  bool follow = false;
  if (std::string e = admitHuman(msg, now, follow); !e.empty()) return reject(rejections_.human_capsules, channel, e);
  if (!follow) return;  // a backup estimator while an earlier one is fresh
  last_human_capture_ns_ = human_scratch_->capture_ns;
  ports_.human_out.publish(*human_scratch_);
}

void LcmBridge::onHumanKeypoints(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  if (!armed_) return;
  const ReceiveTime now = receiveTime();
  human_keypoints_t msg;
  if (const auto w = lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), msg); !w.ok) {
    ++rejections_.undecodable;
    return reject(rejections_.human_keypoints, channel, w.reason);
  }
  // Before the body model: its memory of limbs must hold named estimators' frames only.
  if (human_sources_.find(msg.source) < 0) return reject(rejections_.human_keypoints, channel, unknownSource(msg.source));
  // Capsules from the body model are checked like an estimator's own capsules.
  human_capsules_t caps;
  if (std::string e = capsulesFromKeypoints(msg, body_builder_, keypoint_scratch_, caps); !e.empty())
    return reject(rejections_.human_keypoints, channel, e);
  bool follow = false;
  if (std::string e = admitHuman(caps, now, follow); !e.empty()) return reject(rejections_.human_keypoints, channel, e);
  if (!follow) return;
  last_human_capture_ns_ = human_scratch_->capture_ns;
  ports_.human_out.publish(*human_scratch_);
}

void LcmBridge::onScene(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  if (!armed_) return;
  const ReceiveTime now = receiveTime();
  scene_t msg;
  if (const auto w = lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), msg); !w.ok) {
    ++rejections_.undecodable;
    return reject(rejections_.scenes, channel, w.reason);
  }
  if (std::string e = admitOperator(rbuf, channel, msg.auth, msg.utime, now); !e.empty()) return reject(rejections_.scenes, channel, e);
  if (std::string e = checkScene(msg, config_.human, now, *scene_scratch_); !e.empty())
    return reject(rejections_.scenes, channel, e);
  last_scene_ns_ = now.monotonic_ns;
  ports_.scene_out.writeFromWriter(*scene_scratch_);
  logInfo("input", "scene %lld from '%s' accepted: %d capsules, %d spheres, %d boxes", static_cast<long long>(msg.sequence),
          msg.auth.client.c_str(), msg.n_capsules, msg.n_spheres, msg.n_boxes);
}

void LcmBridge::onGoal(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  if (!armed_) return;
  const ReceiveTime now = receiveTime();
  goal_t msg;
  if (const auto w = lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), msg); !w.ok) {
    ++rejections_.undecodable;
    return reject(rejections_.goals, channel, w.reason);
  }
  if (std::string e = admitOperator(rbuf, channel, msg.auth, msg.utime, now); !e.empty()) return reject(rejections_.goals, channel, e);
  GoalFrame goal;
  if (std::string e = checkGoal(msg, config_.robot, config_.goals, now, goal); !e.empty())
    return reject(rejections_.goals, channel, e);
  last_goal_ns_ = now.monotonic_ns;
  ports_.goal_out.writeFromWriter(goal);
  if (goal.joint_goal)
    logInfo("goal", "goal %lld from '%s' accepted: joint target", static_cast<long long>(goal.goal_id), msg.auth.client.c_str());
  else
    logInfo("goal", "goal %lld from '%s' accepted: TCP to (%.3f, %.3f, %.3f) m, tolerance %.3f m", static_cast<long long>(goal.goal_id),
            msg.auth.client.c_str(), goal.p_world_tcp_m[0], goal.p_world_tcp_m[1], goal.p_world_tcp_m[2], goal.position_tolerance_m);
}

void LcmBridge::onCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  if (!armed_) return;
  const ReceiveTime now = receiveTime();
  command_t msg;
  if (const auto w = lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), msg); !w.ok) {
    ++rejections_.undecodable;
    return reject(rejections_.commands, channel, w.reason);
  }
  if (std::string e = admitOperator(rbuf, channel, msg.auth, msg.utime, now); !e.empty())
    return reject(rejections_.commands, channel, e);
  if (std::string e = checkCommand(msg, config_.operator_channel.accept_enable_resume); !e.empty())
    return reject(rejections_.commands, channel, e + " (from '" + msg.auth.client + "')");
  OperatorRequest r;
  r.command = static_cast<OperatorCommand>(msg.command);
  r.counter = msg.auth.counter;
  const std::size_t n = std::min(msg.auth.client.size(), r.client.size() - 1);
  std::copy_n(msg.auth.client.begin(), n, r.client.begin());
  if (!ports_.commands_out.tryPush(r)) reject(rejections_.commands, channel, "command queue full");
}

std::string LcmBridge::admitOperator(const lcm::ReceiveBuffer* rbuf, const std::string& channel, const operator_auth_t& auth,
                                     std::int64_t utime_us, ReceiveTime now) {
  return operator_gate_.admit(channel, static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size, auth, utime_us, now);
}

// ---- outputs ------------------------------------------------------------------------------------

std::int64_t LcmBridge::wallUs(std::int64_t monotonic_ns) const {
  const std::int64_t offset_ns = clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC);
  return (monotonic_ns + offset_ns) / 1000;
}

void LcmBridge::drainTelemetry() {
  TelemetrySample s;
  while (ports_.telemetry_in.tryPop(s)) {
    // The torque loop cannot log: its plan refusals are reported here, like refused inputs.
    if (have_telemetry_ && s.counters.rejected_plans > latest_.counters.rejected_plans) {
      last_rejection_ = std::string("plan from the planner: ") + toString(s.last_reject_reason);
      logRateLimited(LogLevel::kWarning, "torque", "refused %s (%llu so far)", last_rejection_.c_str(),
                     static_cast<unsigned long long>(s.counters.rejected_plans));
    }
    black_box_.record(s);
    latest_ = s;
    have_telemetry_ = true;
  }
}

void LcmBridge::publishRobotState() {
  robot_state_t m;
  m.utime = wallUs(latest_.t_ns);
  m.sequence = ++state_sequence_;
  m.mode = static_cast<std::int8_t>(latest_.mode);
  m.n_joints = latest_.dof;
  const auto n = static_cast<std::size_t>(latest_.dof);
  m.q_rad.assign(latest_.q_rad.begin(), latest_.q_rad.begin() + static_cast<std::ptrdiff_t>(n));
  m.v_rad_s.assign(latest_.v_rad_s.begin(), latest_.v_rad_s.begin() + static_cast<std::ptrdiff_t>(n));
  m.tau_measured_Nm.assign(latest_.tau_measured_Nm.begin(), latest_.tau_measured_Nm.begin() + static_cast<std::ptrdiff_t>(n));
  m.tau_commanded_Nm.assign(latest_.tau_cmd_Nm.begin(), latest_.tau_cmd_Nm.begin() + static_cast<std::ptrdiff_t>(n));
  m.speed_scale = latest_.safety.speed_scale;
  m.separation_m = lcmSeparation(latest_.safety.separation_m);
  m.protective_separation_m = latest_.safety.protective_separation_m;
  lcm_.publish(config_.lcm.channels.robot_state, &m);
}

void LcmBridge::publishPlan(const PlanReport& r) {
  const control::Plan& p = r.plan;
  plan_t m;
  m.utime = wallUs(r.plan_state_ns);
  m.sequence = static_cast<std::int64_t>(p.sequence);
  m.goal_id = r.goal_id;
  m.scoring = r.cat_scoring ? plan_t::SCORING_CAT : plan_t::SCORING_VANILLA;
  m.n_rollouts = r.rollouts;
  m.dt_s = p.dt_s;
  m.n_stages = std::min<std::int32_t>(p.stages + 1, plan_t::MAX_STAGES);
  m.n_joints = p.dof;
  control::PlanBoundaries b;
  b.build(p);
  const auto stages = static_cast<std::size_t>(m.n_stages);
  const auto dof = static_cast<std::size_t>(p.dof);
  m.q_rad.assign(stages, std::vector<double>(dof));
  m.v_rad_s.assign(stages, std::vector<double>(dof));
  m.a_rad_s2.assign(stages, std::vector<double>(dof));
  for (std::size_t i = 0; i < stages; ++i)
    for (std::size_t j = 0; j < dof; ++j) {
      m.q_rad[i][j] = b.q_rad[i][j];
      m.v_rad_s[i][j] = b.v_rad_s[i][j];
      m.a_rad_s2[i][j] = static_cast<int>(i) < p.stages ? p.a_rad_s2[i][j] : 0.0;
    }
  m.cost_min = r.cost_min;
  m.cost_mean = r.cost_mean;
  m.cost_max = r.cost_max;
  m.cost_plan = r.cost_plan;
  m.effective_samples = r.effective_samples;
  m.survival_min = r.survival_min;
  m.survival_mean = r.survival_mean;
  m.survival_max = r.survival_max;
  m.terminated_fraction = r.terminated_fraction;
  m.min_clearance_m = r.predicted_min_clearance_m;
  m.compute_time_s = r.compute_time_s;
  lcm_.publish(config_.lcm.channels.plan, &m);

  if (plan_times_s_.size() < kPlanTimeWindow) {
    plan_times_s_.push_back(r.compute_time_s);
  } else {
    plan_times_s_[plan_times_next_] = r.compute_time_s;
    plan_times_next_ = (plan_times_next_ + 1) % kPlanTimeWindow;
  }
}

void LcmBridge::publishRollouts(const RolloutSample& s) {
  rollouts_t m;
  m.utime = wallUs(s.state_ns);
  m.plan_sequence = static_cast<std::int64_t>(s.plan_sequence);
  m.dt_s = s.dt_s;
  m.n_rollouts = std::min<std::int32_t>(s.rollouts, rollouts_t::MAX_ROLLOUTS);
  m.n_stages = std::min<std::int32_t>(s.stages, rollouts_t::MAX_STAGES);
  const auto rollouts = static_cast<std::size_t>(m.n_rollouts);
  const auto stages = static_cast<std::size_t>(m.n_stages);
  m.p_world_tcp_m.assign(rollouts, std::vector<std::vector<double>>(stages, std::vector<double>(3)));
  for (std::size_t r = 0; r < rollouts; ++r) {
    for (std::size_t i = 0; i < stages; ++i)
      for (std::size_t c = 0; c < 3; ++c) m.p_world_tcp_m[r][i][c] = s.p_world_tcp_m[r][i][c];
  }
  m.weight.assign(s.weight.begin(), s.weight.begin() + static_cast<std::ptrdiff_t>(rollouts));
  m.survival.assign(s.survival.begin(), s.survival.begin() + static_cast<std::ptrdiff_t>(rollouts));
  lcm_.publish(config_.lcm.channels.rollouts, &m);
}

void LcmBridge::publishFinal() {
  drainTelemetry();
  // A capture still in its tail is written now, so that the last status names its file.
  black_box_.flush();
  black_box_.waitIdle();
  if (have_telemetry_ && latest_.pose_known) publishRobotState();
  publishStatus();
}

void LcmBridge::publishStatus() {
  const std::int64_t now = clockNs(CLOCK_MONOTONIC);
  const auto age = [now](std::int64_t t_ns) { return t_ns < 0 ? -1.0 : static_cast<double>(now - t_ns) * 1e-9; };
  status_t m;
  m.utime = wallUs(now);
  m.sequence = ++status_sequence_;
  m.mode = static_cast<std::int8_t>(latest_.mode);
  m.fault_flags = faultFlag(latest_.fault_reason);
  const bool planner_silent =
      have_report_ && now - report_.t_ns > std::chrono::nanoseconds(config_.torque_loop.heartbeat_timeout).count();
  if (planner_silent) m.fault_flags |= +status_t::FAULT_PLANNER_HEARTBEAT;
  if (have_report_ && report_.human_stale) m.fault_flags |= +status_t::FAULT_HUMAN_DATA_STALE;
  m.fault_joint = latest_.fault_joint;
  std::string fault_text;
  if (latest_.fault_reason != FaultReason::kNone) {
    fault_text = toString(latest_.fault_reason);
    if (latest_.fault_joint >= 0 && latest_.fault_joint < config_.robot.model.dof())
      fault_text += " on joint " + std::to_string(latest_.fault_joint + 1) + " (" +
                    config_.robot.model.joints[static_cast<std::size_t>(latest_.fault_joint)].name + ")";
  } else if (planner_silent) {
    fault_text = "planner heartbeat lost";
  }
  m.fault_text = fit(fault_text, status_t::MAX_STRING_LENGTH);
  m.loop_period_s = std::chrono::duration<double>(config_.torque_loop.period).count();
  m.loop_cycles = static_cast<std::int64_t>(latest_.counters.cycles);
  m.loop_latency_mean_s = latency_.mean_s;
  m.loop_latency_p50_s = latency_.p50_s;
  m.loop_latency_p99_s = latency_.p99_s;
  m.loop_latency_max_s = latency_.max_s;
  m.missed_cycles = static_cast<std::int64_t>(ports_.torque_periodic.missedCycles());
  m.plan_time_p50_s = percentileOf(plan_times_s_, 0.5);
  m.plan_time_p99_s = percentileOf(plan_times_s_, 0.99);
  m.plan_time_max_s = plan_times_s_.empty() ? 0.0 : *std::max_element(plan_times_s_.begin(), plan_times_s_.end());
  const arm::BusHealth health = ports_.arm.health();
  m.can_errors = static_cast<std::int64_t>(health.error_frames + latest_.counters.failed_exchanges + (health.bus_off ? 1 : 0));
  m.can_missed_replies = static_cast<std::int64_t>(latest_.counters.missed_replies);
  m.rejected_human_capsules = static_cast<std::int64_t>(rejections_.human_capsules);
  m.rejected_scenes = static_cast<std::int64_t>(rejections_.scenes);
  m.rejected_goals = static_cast<std::int64_t>(rejections_.goals);
  m.rejected_commands = static_cast<std::int64_t>(rejections_.commands);
  m.rejected_plans = static_cast<std::int64_t>(latest_.counters.rejected_plans);
  m.last_rejection = fit(last_rejection_, status_t::MAX_STRING_LENGTH);
  m.human_capsules_age_s = age(last_human_capture_ns_);
  m.scene_age_s = age(last_scene_ns_);
  m.goal_age_s = age(last_goal_ns_);
  m.plan_age_s = have_report_ && report_.plan.sequence != 0 ? static_cast<double>(now - report_.plan_state_ns) * 1e-9 : -1.0;
  m.robot_state_age_s = have_telemetry_ ? age(latest_.t_ns) : -1.0;
  m.goal_id = report_.goal_id;
  m.goal_state = static_cast<std::int8_t>(report_.goal_state);
  m.goals_reached = report_.goals_reached;
  m.goal_position_error_m = report_.goal_position_error_m;
  m.goal_orientation_error_rad = report_.goal_orientation_error_rad;
  m.rejected_human_keypoints = static_cast<std::int64_t>(rejections_.human_keypoints);
  m.phase = static_cast<std::int8_t>(ports_.phase.load(std::memory_order_acquire));
  m.contact_brakes = static_cast<std::int64_t>(report_.contact_brakes);
  m.contact_brakes_worse = static_cast<std::int64_t>(report_.contact_brakes_worse);
  m.contact_both_touch = static_cast<std::int64_t>(report_.contact_both_touch);
  m.human_capsules_predicted = report_.human_predicted;
  m.rejected_foreign = static_cast<std::int64_t>(rejections_.foreign);
  m.human_source = fit(human_sources_.followedName(), status_t::MAX_STRING_LENGTH);
  m.human_sequence_gaps = static_cast<std::int64_t>(human_sources_.sequenceGaps());
  m.can_unexpected_frames = static_cast<std::int64_t>(health.unexpected_frames);
  m.can_last_unexpected_id = health.last_unexpected_id;
  const SafetySample& safety = latest_.safety;
  m.separation_m = lcmSeparation(safety.separation_m);
  m.protective_separation_m = safety.protective_separation_m;
  m.speed_scale = safety.speed_scale;
  m.speed_scaled_cycles = static_cast<std::int64_t>(latest_.counters.scaled_cycles);
  m.contacts = static_cast<std::int64_t>(latest_.counters.contacts);
  m.contact_joint = safety.contact_joint;
  m.contact_torque_Nm = safety.contact_torque_Nm;
  m.black_box_path = fitPath(black_box_.lastPath(), status_t::MAX_STRING_LENGTH);
  // The second master's bus and id, which the loop's fault reason and joint do not carry.
  if (latest_.fault_reason == FaultReason::kSecondMaster && health.second_master_bus >= 0 &&
      health.second_master_bus < static_cast<int>(config_.arm.buses.size())) {
    char id[16];
    std::snprintf(id, sizeof id, "0x%03X", static_cast<unsigned>(health.second_master_id));
    m.fault_text = fit(fault_text + ": another master sends command id " + id + " on bus " +
                           config_.arm.buses[static_cast<std::size_t>(health.second_master_bus)].name,
                       status_t::MAX_STRING_LENGTH);
  }
  lcm_.publish(config_.lcm.channels.status, &m);
}

}  // namespace cosmik::daemon
