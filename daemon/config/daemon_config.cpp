#include "daemon/config/daemon_config.hpp"

#include <arpa/inet.h>
#include <net/if.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "daemon/human_input/body_model_yaml.hpp"
#include "drivers/arm/joint_motor_fit.hpp"
#include "drivers/sim/plant_yaml.hpp"
#include "planner/config/yaml_map.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config_yaml.hpp"
#include "planner/mppi/scene_yaml.hpp"

namespace cosmik::daemon {
namespace {

namespace fs = std::filesystem;
using config::YamlMap;
using std::chrono::milliseconds;
using std::chrono::microseconds;

WorldBox readBox(const YamlMap& m, const WorldBox& fallback) {
  m.rejectUnknown({"min_m", "max_m"});
  WorldBox b{m.vec3("min_m", fallback.min_m), m.vec3("max_m", fallback.max_m)};
  if (!(b.min_m.array() < b.max_m.array()).all()) m.fail("max_m", "must exceed min_m on every axis");
  return b;
}

ThreadPlacement readPlacement(const YamlMap& m, const ThreadPlacement& fallback) {
  ThreadPlacement p;
  p.fifo_priority = m.integer("priority", fallback.fifo_priority);
  if (p.fifo_priority < 0 || p.fifo_priority > 99) m.fail("priority", "must be 0 (SCHED_OTHER) or 1..99 (SCHED_FIFO)");
  p.cpus = m.integers("cpus", fallback.cpus);
  for (int c : p.cpus)
    if (c < 0) m.fail("cpus", "CPU numbers must be >= 0");
  return p;
}

milliseconds readMs(const YamlMap& m, const char* key, milliseconds fallback, bool allow_zero = false) {
  return milliseconds(std::lround(m.positive(key, static_cast<double>(fallback.count()), allow_zero)));
}

std::string resolveRobot(const std::string& value, const fs::path& config_dir) {
  const bool looks_like_path = value.find('/') != std::string::npos || value.ends_with(".yaml");
  if (looks_like_path) {
    const fs::path p = fs::path(value).is_absolute() ? fs::path(value) : config_dir / value;
    return p.lexically_normal().string();
  }
  // A shipped robot by name: planner/robots/NAME/NAME.yaml next to the default one.
  const fs::path robots = fs::path(model::defaultRobotYaml()).parent_path().parent_path();
  return (robots / value / (value + ".yaml")).string();
}

// With the PD on the motors every gain travels in the MIT frame, whose field the motor clamps to
// its range (joint side: the motor's range times gear_ratio^2). A clamped kd leaves the joint
// underdamped without any sign of it, so a gain that does not fit is a configuration error.
void checkMotorSideGains(const YamlMap& g, const DaemonConfig& c, int dof) {
  const auto check = [&](const char* key, const std::array<double, control::kPlanMaxDof>& gains, bool kd) {
    for (int j = 0; j < dof; ++j) {
      const arm::MotorConfig& motor = c.arm.motors[static_cast<std::size_t>(j)];
      const double g2 = motor.gear_ratio * motor.gear_ratio;
      const double lo = (kd ? motor.ranges.kd_min : motor.ranges.kp_min) * g2;
      const double hi = (kd ? motor.ranges.kd_max : motor.ranges.kp_max) * g2;
      const double value = gains[static_cast<std::size_t>(j)];
      if (value >= lo && value <= hi) continue;
      const char* field = kd ? "kd" : "kp";
      char why[512];
      std::snprintf(why, sizeof why,
                    "joint %d (%s): %g%s does not fit its motor's MIT field (pd_location motor): the motor takes "
                    "%g..%g (%s_min..%s_max %g..%g x gear_ratio^2 %g) and would clamp it",
                    j + 1, c.robot.model.joints[static_cast<std::size_t>(j)].name.c_str(), value,
                    g.has(key) ? "" : " (the default)", lo, hi, field, field, lo / g2, hi / g2, g2);
      g.fail(key, why);
    }
  };
  check("kp_Nm_rad", c.gains.kp_Nm_rad, false);
  check("kd_Nms_rad", c.gains.kd_Nms_rad, true);
}

void readTorqueLoop(const YamlMap& m, DaemonConfig& c, int dof) {
  m.rejectUnknown({"priority", "cpus", "pd_location", "reference", "reply_budget_us", "q_clamp_margin_rad", "q_fault_margin_rad",
                   "v_fault_fraction", "tau_fault_fraction", "stop_accel_fraction", "max_plan_age_ms",
                   "heartbeat_timeout_ms", "max_plan_deviation_rad", "max_retime_ms", "missed_reply_limit", "fault_damping_ms",
                   "gains"});
  c.torque_thread = readPlacement(m, c.torque_thread);
  if (c.torque_thread.fifo_priority == 0 && c.require_rt)
    m.fail("priority", "require_rt is set, so the torque thread needs a SCHED_FIFO priority 1..99");
  TorqueLoopConfig& t = c.torque_loop;
  t.period = c.arm.period;
  t.pd_location = m.choice("pd_location", "host", {"host", "motor"}) == "host" ? PdLocation::kHost : PdLocation::kMotor;
  t.reference_timing = m.choice("reference", "continuous", {"continuous", "hold_first_stage"}) == "continuous"
                           ? control::ReferenceTiming::kContinuous
                           : control::ReferenceTiming::kHoldFirstStage;
  t.reply_budget = microseconds(std::lround(m.positive("reply_budget_us", static_cast<double>(
                                                          std::chrono::duration_cast<microseconds>(t.reply_budget).count()))));
  if (t.reply_budget >= t.period) m.fail("reply_budget_us", "must be below the period (arm.period_us)");
  t.q_clamp_margin_rad = m.positive("q_clamp_margin_rad", t.q_clamp_margin_rad, true);
  t.q_fault_margin_rad = m.positive("q_fault_margin_rad", t.q_fault_margin_rad, true);
  t.v_fault_fraction = m.positive("v_fault_fraction", t.v_fault_fraction, true);
  t.tau_fault_fraction = m.positive("tau_fault_fraction", t.tau_fault_fraction, true);
  t.stop_accel_fraction = m.positive("stop_accel_fraction", t.stop_accel_fraction);
  if (t.stop_accel_fraction > 1.0) m.fail("stop_accel_fraction", "must be in (0, 1]");
  // Plans come every planning period; while the planner beats, a followed plan this old means
  // its successors were refused. The arm then stops instead of finishing the horizon blind to
  // the person.
  constexpr milliseconds kDaemonMaxPlanAge{250};
  t.max_plan_age = readMs(m, "max_plan_age_ms", kDaemonMaxPlanAge, true);
  t.heartbeat_timeout = readMs(m, "heartbeat_timeout_ms", std::chrono::duration_cast<milliseconds>(t.heartbeat_timeout));
  t.max_plan_deviation_rad = m.positive("max_plan_deviation_rad", t.max_plan_deviation_rad);
  t.max_retime = readMs(m, "max_retime_ms", std::chrono::duration_cast<milliseconds>(t.max_retime), true);
  const int limit = m.integer("missed_reply_limit", static_cast<int>(t.missed_reply_limit));
  if (limit < 1) m.fail("missed_reply_limit", "must be >= 1");
  t.missed_reply_limit = static_cast<std::uint32_t>(limit);
  t.fault_damping_time = readMs(m, "fault_damping_ms", std::chrono::duration_cast<milliseconds>(t.fault_damping_time));

  const YamlMap g = m.map("gains");
  g.rejectUnknown({"kp_Nm_rad", "kd_Nms_rad"});
  const auto readGains = [&](const char* key, std::array<double, control::kPlanMaxDof>& out) {
    if (!g.has(key)) return;
    const std::vector<double> v = g.numbers(key, {});
    if (static_cast<int>(v.size()) != dof)
      g.fail(key, "expected " + std::to_string(dof) + " values (one per joint), got " + std::to_string(v.size()));
    for (int j = 0; j < dof; ++j) {
      if (!(v[static_cast<std::size_t>(j)] >= 0.0) || !std::isfinite(v[static_cast<std::size_t>(j)]))
        g.fail(key, "joint " + std::to_string(j + 1) + ": must be finite and >= 0");
      out[static_cast<std::size_t>(j)] = v[static_cast<std::size_t>(j)];
    }
  };
  readGains("kp_Nm_rad", c.gains.kp_Nm_rad);
  readGains("kd_Nms_rad", c.gains.kd_Nms_rad);
  if (t.pd_location == PdLocation::kMotor) checkMotorSideGains(g, c, dof);
}

void readPlanner(const YamlMap& m, DaemonConfig& c, int dof) {
  m.rejectUnknown({"priority", "cpus", "mppi", "step_budget_fraction", "min_samples", "replan", "contact_guard"});
  c.planner_thread = readPlacement(m, c.planner_thread);
  if (c.planner_thread.fifo_priority >= c.torque_thread.fifo_priority && c.torque_thread.fifo_priority > 0)
    m.fail("priority", "must be below the torque thread's (" + std::to_string(c.torque_thread.fifo_priority) + ")");
  mppi::applyConfigYaml(m.map("mppi"), c.planner);
  if (const std::string e = c.planner.validate(dof); !e.empty()) throw std::invalid_argument(m.keyPath("mppi") + "." + e);
  if (c.planner.horizon > control::kPlanMaxStages)
    throw std::invalid_argument(m.keyPath("mppi") + ".horizon: at most " + std::to_string(control::kPlanMaxStages) +
                                " stages fit a plan");
  SampleBudgetConfig& b = c.sample_budget;
  b.step_fraction = m.positive("step_budget_fraction", b.step_fraction);
  if (b.step_fraction > 1.0) m.fail("step_budget_fraction", "must be in (0, 1] (a share of the planning period)");
  // Unset, the floor is 64 or K itself when K is smaller (a planner with few rollouts keeps them).
  b.min_samples = m.integer("min_samples", std::min(b.min_samples, c.planner.samples));
  if (b.min_samples < 1 || b.min_samples > c.planner.samples)
    m.fail("min_samples", "must be in [1, mppi.samples = " + std::to_string(c.planner.samples) + "]");
  const YamlMap r = m.map("replan");
  r.rejectUnknown({"mode", "max_position_error_rad", "max_velocity_error_rad_s"});
  c.replan.mode = r.choice("mode", "reference", {"reference", "measured"}) == "reference"
                      ? control::ReplanPolicy::Mode::kReference
                      : control::ReplanPolicy::Mode::kMeasured;
  c.replan.max_position_error_rad = r.positive("max_position_error_rad", c.replan.max_position_error_rad);
  c.replan.max_velocity_error_rad_s = r.positive("max_velocity_error_rad_s", c.replan.max_velocity_error_rad_s);
  const YamlMap g = m.map("contact_guard");
  g.rejectUnknown({"window_s", "min_deepening_m", "executed_s"});
  c.contact_guard.window_s = g.positive("window_s", c.contact_guard.window_s, /*allow_zero=*/true);
  if (c.contact_guard.window_s > c.planner.horizon * c.planner.dt_s)
    g.fail("window_s", "must be within the plan's horizon (mppi.horizon x dt_s = " + std::to_string(c.planner.horizon * c.planner.dt_s) + " s)");
  c.contact_guard.min_deepening_m = g.positive("min_deepening_m", c.contact_guard.min_deepening_m, /*allow_zero=*/true);
  c.contact_guard.executed_s = g.positive("executed_s", c.contact_guard.executed_s, /*allow_zero=*/true);
}

Ipv4Network parseIpv4Network(const YamlMap& m, const char* key, const std::string& text) {
  const std::size_t slash = text.find('/');
  const std::string address = text.substr(0, slash);
  int bits = 32;
  if (slash != std::string::npos) {
    const std::string b = text.substr(slash + 1);
    if (b.empty() || b.size() > 2 || b.find_first_not_of("0123456789") != std::string::npos || std::stoi(b) > 32)
      m.fail(key, "'" + text + "': the prefix length after / must be 0..32");
    bits = std::stoi(b);
  }
  in_addr a{};
  if (inet_pton(AF_INET, address.c_str(), &a) != 1) m.fail(key, "'" + text + "' is not an IPv4 address or network (a.b.c.d[/n])");
  Ipv4Network n;
  n.mask = bits == 0 ? 0u : ~std::uint32_t{0} << (32 - bits);
  n.address = ntohl(a.s_addr) & n.mask;
  n.text = text;
  return n;
}

void readAcceptFrom(const YamlMap& m, LcmConfig& l) {
  m.rejectUnknown({"interfaces", "peers"});
  const auto names = [&](const char* key) {
    std::vector<std::string> out = m.texts(key, {});
    for (const std::string& name : out)
      if (name.empty()) m.fail(key, "expected a list of names");
    return out;
  };
  l.accept_interfaces = names("interfaces");
  for (const std::string& i : l.accept_interfaces)
    if (i == "lo" || i.size() >= IF_NAMESIZE) m.fail("interfaces", "'" + i + "': " + (i == "lo" ? "this host is always accepted" : "not an interface name"));
  for (const std::string& p : names("peers")) l.accept_peers.push_back(parseIpv4Network(m, "peers", p));
}

void readOperator(const YamlMap& m, const fs::path& config_dir, OperatorConfig& o) {
  m.rejectUnknown({"key_file", "max_age_ms", "max_future_ms", "accept_enable_resume"});
  const std::string key = m.text("key_file", o.key_file);
  if (key.empty()) m.fail("key_file", "must not be empty");
  o.key_file = fs::path(key).is_absolute() ? key : (config_dir / key).lexically_normal().string();
  o.max_age = readMs(m, "max_age_ms", o.max_age);
  o.max_future = readMs(m, "max_future_ms", o.max_future, true);
  o.accept_enable_resume = m.boolean("accept_enable_resume", o.accept_enable_resume);
}

void readLcm(const YamlMap& m, LcmConfig& l) {
  m.rejectUnknown({"url", "robot_state_rate_hz", "rollouts_rate_hz", "channels", "accept_from"});
  l.url = m.text("url", l.url);
  if (l.url.empty()) m.fail("url", "must not be empty");
  l.robot_state_rate_hz = m.positive("robot_state_rate_hz", l.robot_state_rate_hz);
  if (l.robot_state_rate_hz < 100.0 || l.robot_state_rate_hz > 1000.0)
    m.fail("robot_state_rate_hz", "must be in [100, 1000] (the torque loop runs at 1 kHz)");
  l.rollouts_rate_hz = m.number("rollouts_rate_hz", l.rollouts_rate_hz);
  if (!(l.rollouts_rate_hz >= 0.0 && l.rollouts_rate_hz <= 10.0))
    m.fail("rollouts_rate_hz", "must be in [0, 10] (0: off; a debug channel for viewers)");
  const YamlMap ch = m.map("channels");
  ch.rejectUnknown({"human_capsules", "human_keypoints", "scene", "goal", "command", "robot_state", "plan", "status", "rollouts"});
  LcmChannels& c = l.channels;
  for (auto [key, value] : {std::pair{"human_capsules", &c.human_capsules}, std::pair{"human_keypoints", &c.human_keypoints},
                            std::pair{"scene", &c.scene}, std::pair{"goal", &c.goal}, std::pair{"command", &c.command},
                            std::pair{"robot_state", &c.robot_state}, std::pair{"plan", &c.plan},
                            std::pair{"status", &c.status}, std::pair{"rollouts", &c.rollouts}}) {
    *value = ch.text(key, *value);
    if (value->empty()) ch.fail(key, "channel name must not be empty");
  }  readAcceptFrom(m.map("accept_from"), l);
}

void readHuman(const YamlMap& m, HumanInputConfig& h) {
  m.rejectUnknown({"sources", "max_age_ms", "stale_policy", "speed_bound_m_s", "inflate_by_age", "max_inflation_m", "required",
                   "max_future_ms", "max_radius_m", "box", "body_model", "prediction", "uncertainty"});
  if (m.has("sources")) {
    // Each an estimator's name, or {name, clock_offset_ms}.
    const std::vector<YamlMap> list = m.maps("sources", "name");
    if (list.empty()) m.fail("sources", "expected a list of at least one estimator (human_*_t.source)");
    h.sources.clear();
    for (const YamlMap& e : list) {
      e.rejectUnknown({"name", "clock_offset_ms"});
      HumanSource src;
      src.name = e.text("name");
      const double offset_ms = e.number("clock_offset_ms", 0.0);
      if (std::abs(offset_ms) > 10'000.0) e.fail("clock_offset_ms", "beyond 10 s: synchronise the clocks (chrony, PTP) first");
      src.clock_offset = std::chrono::microseconds(std::llround(offset_ms * 1000.0));
      if (src.name.size() > 64) e.fail("name", "a source name of 1..64 characters");
      for (const HumanSource& other : h.sources)
        if (other.name == src.name) e.fail("name", "'" + src.name + "' is listed twice");
      h.sources.push_back(src);
    }
  }
  h.max_age = readMs(m, "max_age_ms", h.max_age);
  h.stale_policy = m.choice("stale_policy", "stop", {"stop", "inflate"}) == "stop" ? StaleHumanPolicy::kStop
                                                                                   : StaleHumanPolicy::kInflate;
  h.speed_bound_m_s = m.positive("speed_bound_m_s", h.speed_bound_m_s);
  h.inflate_by_age = m.boolean("inflate_by_age", h.inflate_by_age);
  h.max_inflation_m = m.positive("max_inflation_m", h.max_inflation_m);
  h.required = m.boolean("required", h.required);
  h.max_future = readMs(m, "max_future_ms", h.max_future, true);
  h.max_radius_m = m.positive("max_radius_m", h.max_radius_m);
  h.box = readBox(m.map("box"), h.box);
  h.body_model = human_input::parseBodyModel(m.map("body_model"));
  const YamlMap p = m.map("prediction");
  p.rejectUnknown({"lookahead_s", "window_frames", "min_speed_m_s", "radius_growth_m_s", "rest_radius_growth_m_s"});
  HumanPredictionConfig& hp = h.prediction;
  hp.lookahead_s = p.positive("lookahead_s", hp.lookahead_s, /*allow_zero=*/true);
  if (hp.lookahead_s > 1.0) p.fail("lookahead_s", "must be at most 1 s (constant velocity does not hold longer)");
  hp.window_frames = p.integer("window_frames", hp.window_frames);
  if (hp.window_frames < 3 || hp.window_frames > 30) p.fail("window_frames", "must be in [3, 30] (a fit needs 3 frames)");
  hp.min_speed_m_s = p.positive("min_speed_m_s", hp.min_speed_m_s, /*allow_zero=*/true);
  hp.radius_growth_m_s = p.positive("radius_growth_m_s", hp.radius_growth_m_s, /*allow_zero=*/true);
  hp.rest_radius_growth_m_s = p.positive("rest_radius_growth_m_s", hp.rest_radius_growth_m_s, /*allow_zero=*/true);
  const YamlMap u = m.map("uncertainty");
  u.rejectUnknown({"mode", "sigmas", "draws", "clip_sigmas", "residual_sigmas"});
  HumanUncertaintyConfig& hu = h.uncertainty;
  hu.mode = u.choice("mode", "inflate", {"inflate", "sample"}) == "inflate" ? HumanUncertaintyMode::kInflate
                                                                          : HumanUncertaintyMode::kSample;
  hu.sigmas = u.positive("sigmas", hu.sigmas, /*allow_zero=*/true);
  if (hu.sigmas > 10.0) u.fail("sigmas", "must be at most 10 (std-devs of the reported uncertainty)");
  hu.draws = u.integer("draws", hu.draws);
  if (hu.draws < 1 || hu.draws > 64) u.fail("draws", "must be in [1, 64]");
  hu.clip_sigmas = u.positive("clip_sigmas", hu.clip_sigmas);
  if (hu.clip_sigmas > 10.0) u.fail("clip_sigmas", "must be in (0, 10]");
  hu.residual_sigmas = u.positive("residual_sigmas", hu.residual_sigmas, /*allow_zero=*/true);
  if (hu.residual_sigmas > 10.0) u.fail("residual_sigmas", "must be in [0, 10]");
}

void readGoals(const YamlMap& m, GoalPolicy& g) {
  m.rejectUnknown({"box", "settle_speed_rad_s", "settle_time_ms", "max_position_tolerance_m"});
  g.box = readBox(m.map("box"), g.box);
  g.settle_speed_rad_s = m.positive("settle_speed_rad_s", g.settle_speed_rad_s);
  g.settle_time = readMs(m, "settle_time_ms", g.settle_time, true);
  g.max_position_tolerance_m = m.positive("max_position_tolerance_m", g.max_position_tolerance_m);
}

void readFaultInjection(const YamlMap& m, DaemonConfig& c) {
  m.rejectUnknown({"planner", "at_plan", "stall_ms"});
  FaultInjection& f = c.fault_injection;
  const std::string kind = m.choice("planner", "none", {"none", "stall", "crash", "nan_plan", "blind"});
  f.planner = kind == "stall" ? PlannerFault::kStall
              : kind == "crash" ? PlannerFault::kCrash
              : kind == "nan_plan" ? PlannerFault::kNanPlan
              : kind == "blind" ? PlannerFault::kBlind
                                   : PlannerFault::kNone;
  f.at_plan = m.integer("at_plan", static_cast<int>(f.at_plan));
  if (f.at_plan < 1) m.fail("at_plan", "must be >= 1");
  f.stall = readMs(m, "stall_ms", f.stall);
  if (f.planner == PlannerFault::kNone) return;
  for (const arm::BusConfig& b : c.arm.buses)
    if (b.uri.rfind("loopback:", 0) != 0)
      m.fail("planner", "fault injection runs only against the simulated arm (every arm bus loopback:), bus " + b.name +
                            " is " + b.uri);
}

// ---- safety: the torque loop's safety layer and the black box --------------------------------

void readSpeedSeparation(const YamlMap& m, DaemonConfig& c) {
  m.rejectUnknown({"enabled", "human_speed_m_s", "reaction_time_s", "stopping_time_s", "stopping_distance_m",
                   "intrusion_distance_m", "position_uncertainty_m", "slowdown_time_s", "collaborative_distance_m",
                   "collaborative_speed_m_s", "cap_retreat", "zone_deceleration_m_s2", "resume_time_s"});
  SpeedSeparationConfig& s = c.torque_loop.speed_separation;
  s.enabled = m.boolean("enabled", s.enabled);
  s.human_speed_m_s = m.positive("human_speed_m_s", s.human_speed_m_s, true);
  s.reaction_time_s = m.positive("reaction_time_s", s.reaction_time_s, true);
  s.stopping_time_s = m.positive("stopping_time_s", s.stopping_time_s);
  s.stopping_distance_m = m.positive("stopping_distance_m", s.stopping_distance_m, true);
  s.intrusion_distance_m = m.positive("intrusion_distance_m", s.intrusion_distance_m, true);
  s.position_uncertainty_m = m.positive("position_uncertainty_m", s.position_uncertainty_m, true);
  s.slowdown_time_s = m.positive("slowdown_time_s", s.slowdown_time_s, true);
  s.collaborative_distance_m = m.positive("collaborative_distance_m", s.collaborative_distance_m, true);
  s.collaborative_speed_m_s = m.positive("collaborative_speed_m_s", s.collaborative_speed_m_s);
  s.cap_retreat = m.boolean("cap_retreat", s.cap_retreat);
  s.zone_deceleration_m_s2 = m.positive("zone_deceleration_m_s2", s.zone_deceleration_m_s2);
  s.resume_time_s = m.positive("resume_time_s", s.resume_time_s);
  // The stop from the collaborative speed at constant deceleration covers v_c T_s / 2.
  if (s.stopping_distance_m < 0.5 * s.collaborative_speed_m_s * s.stopping_time_s - 1e-9)
    m.fail("stopping_distance_m", "must be at least collaborative_speed_m_s x stopping_time_s / 2 (a stop at "
                                  "constant deceleration covers that much)");
}

void readContactDetection(const YamlMap& m, DaemonConfig& c, int dof) {
  m.rejectUnknown({"enabled", "observer_gain_per_s", "threshold_Nm", "min_cycles_above", "settle_ms", "reaction"});
  ContactDetectorConfig& d = c.torque_loop.contact;
  d.enabled = m.boolean("enabled", d.enabled);
  d.observer_gain_per_s = m.positive("observer_gain_per_s", d.observer_gain_per_s);
  // The observer's filter is stable at any gain; beyond the loop rate it no longer filters.
  const double rate_hz = 1.0 / std::chrono::duration<double>(c.arm.period).count();
  if (d.observer_gain_per_s > rate_hz)
    m.fail("observer_gain_per_s", "must be at most the loop rate (" + std::to_string(std::lround(rate_hz)) + " /s)");
  if (m.has("threshold_Nm")) {
    const std::vector<double> t = m.numbers("threshold_Nm", {});
    if (static_cast<int>(t.size()) != dof)
      m.fail("threshold_Nm", "expected " + std::to_string(dof) + " values (one per joint), got " + std::to_string(t.size()));
    for (int j = 0; j < dof; ++j) {
      const double x = t[static_cast<std::size_t>(j)];
      if (!std::isfinite(x) || x <= 0.0) m.fail("threshold_Nm", "joint " + std::to_string(j + 1) + ": must be finite and > 0");
      d.threshold_Nm[static_cast<std::size_t>(j)] = x;
    }
  }
  d.min_cycles_above = m.integer("min_cycles_above", d.min_cycles_above);
  if (d.min_cycles_above < 1) m.fail("min_cycles_above", "must be >= 1");
  d.settle_ns = std::chrono::nanoseconds(readMs(m, "settle_ms", std::chrono::duration_cast<milliseconds>(std::chrono::nanoseconds(d.settle_ns)), true)).count();
  d.reaction = m.choice("reaction", d.reaction == ContactReaction::kYield ? "yield" : "stop_and_hold",
                        {"stop_and_hold", "yield"}) == "yield"
                   ? ContactReaction::kYield
                   : ContactReaction::kStopAndHold;
}

void readPlausibility(const YamlMap& m, DaemonConfig& c, int dof) {
  static_cast<void>(dof);  // every setting applies to all joints alike
  m.rejectUnknown({"jump_tolerance_rad", "jump_timing_slack_us", "frozen_window_ms", "frozen_band_rad",
                   "frozen_min_reference_motion_rad", "start_pose_tolerance_rad", "last_pose_file"});
  PlausibilityConfig& p = c.torque_loop.plausibility;
  p.jump_tolerance_rad = m.positive("jump_tolerance_rad", p.jump_tolerance_rad);
  p.jump_timing_slack = microseconds(std::lround(m.positive(
      "jump_timing_slack_us", static_cast<double>(std::chrono::duration_cast<microseconds>(p.jump_timing_slack).count()), true)));
  p.frozen_window = readMs(m, "frozen_window_ms", std::chrono::duration_cast<milliseconds>(p.frozen_window));
  p.frozen_band_rad = m.positive("frozen_band_rad", p.frozen_band_rad);
  p.frozen_min_reference_motion_rad = m.positive("frozen_min_reference_motion_rad", p.frozen_min_reference_motion_rad);
  if (p.frozen_band_rad >= p.frozen_min_reference_motion_rad)
    m.fail("frozen_band_rad", "must be below frozen_min_reference_motion_rad (" + std::to_string(p.frozen_min_reference_motion_rad) +
                                  "): a joint following its reference would count as frozen");
  p.start_pose_tolerance_rad = m.positive("start_pose_tolerance_rad", p.start_pose_tolerance_rad);
  const std::string file = m.text("last_pose_file", p.last_pose_file);
  if (file.empty()) {
    p.last_pose_file.clear();
    return;
  }
  // Written after the motors are disabled: only an arm that stays where it is then can be
  // expected there at the next start.
  if (!c.arm.brakes)
    m.fail("last_pose_file", "needs arm.brakes: true: without brakes a disabled arm falls away from the pose "
                             "written at shutdown, so every start would fault (leave it empty)");
  const fs::path config_dir = fs::absolute(fs::path(c.source_path)).parent_path();
  p.last_pose_file = (fs::path(file).is_absolute() ? fs::path(file) : config_dir / file).lexically_normal().string();
}

void readBlackBox(const YamlMap& m, const fs::path& config_dir, DaemonConfig& c) {
  m.rejectUnknown({"enabled", "directory", "history_ms", "tail_ms", "max_files"});
  BlackBoxConfig& b = c.black_box;
  b.enabled = m.boolean("enabled", b.enabled);
  const std::string dir = m.text("directory", b.directory);
  if (dir.empty()) m.fail("directory", "must not be empty");
  b.directory = fs::path(dir).is_absolute() ? dir : (config_dir / dir).lexically_normal().string();
  b.history = readMs(m, "history_ms", b.history);
  if (b.history < c.torque_loop.period) m.fail("history_ms", "must cover at least one torque-loop cycle (arm.period_us)");
  b.tail = readMs(m, "tail_ms", b.tail, /*allow_zero=*/true);
  // Three buffers of history + tail hold every cycle's sample (about 0.7 kB each), locked in RAM.
  if (b.history + b.tail > std::chrono::seconds(10)) m.fail("history_ms", "history_ms + tail_ms must be at most 10000");
  b.max_files = m.integer("max_files", b.max_files);
  if (b.max_files < 1) m.fail("max_files", "must be >= 1");
}

void readSafety(const YamlMap& m, const fs::path& config_dir, DaemonConfig& c, int dof) {
  m.rejectUnknown({"speed_separation", "contact", "plausibility", "black_box"});
  readSpeedSeparation(m.map("speed_separation"), c);
  readContactDetection(m.map("contact"), c, dof);
  readPlausibility(m.map("plausibility"), c, dof);
  readBlackBox(m.map("black_box"), config_dir, c);
}

}  // namespace

DaemonConfig loadDaemonConfig(const std::string& path) {
  const YamlMap top = YamlMap::loadFile(path);
  top.rejectUnknown({"robot", "arm", "torque_loop", "planner", "lcm", "human", "goals", "scene",
                     "operator", "require_rt", "enable_on_start", "enable_timeout_ms", "status_period_ms",
                     "safety", "fault_injection", "plant"});

  DaemonConfig c;
  c.source_path = path;
  c.require_rt = top.boolean("require_rt", c.require_rt);
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  c.robot_yaml = resolveRobot(top.text("robot", "panda"), dir);
  try {
    c.robot = model::loadRobotDescription(c.robot_yaml);
  } catch (const std::exception& e) {
    throw std::invalid_argument(top.keyPath("robot") + ": " + e.what());
  }
  const int dof = c.robot.model.dof();

  if (!top.has("arm")) top.fail("arm", "required (buses and motors of the arm)");
  c.arm = arm::loadArmDriverConfig(top.map("arm"));
  if (static_cast<int>(c.arm.motors.size()) != dof)
    throw std::invalid_argument(top.keyPath("arm") + ".motors: " + std::to_string(c.arm.motors.size()) + " motors for a robot with " +
                                std::to_string(dof) + " joints");
  // Motors drive the robot's joints in list order; a named joint out of that order would put
  // one joint's commands on another's motor.
  for (int j = 0; j < dof; ++j) {
    const std::string& named = c.arm.motors[static_cast<std::size_t>(j)].joint;
    const std::string& joint = c.robot.model.joints[static_cast<std::size_t>(j)].name;
    if (!named.empty() && named != joint)
      throw std::invalid_argument(top.keyPath("arm") + ".motors[" + std::to_string(j) + "].joint: '" + named + "', but joint " +
                                  std::to_string(j + 1) + " of the robot is '" + joint +
                                  "' (motors are listed in the robot's joint order)");
  }
  // Every joint limit inside its motor's MIT ranges: commands beyond them would be clamped.
  arm::checkJointLimitsFitMotors(c.arm, c.robot.model, top.keyPath("arm"));
  // The simulated arm's plant: cosmik-simarm and cosmik-bench read it from the same file.
  if (top.has("plant")) c.plant = sim::readPlantConfig(top.map("plant"), dof);
  c.gains = control::followerGains(c.robot);  // torque_loop.gains override them
  readTorqueLoop(top.map("torque_loop"), c, dof);
  readPlanner(top.map("planner"), c, dof);
  readLcm(top.map("lcm"), c.lcm);
  readOperator(top.map("operator"), dir, c.operator_channel);
  readHuman(top.map("human"), c.human);
  readGoals(top.map("goals"), c.goals);
  c.static_scene = mppi::readStaticScene(top.map("scene"));
  c.enable_on_start = top.boolean("enable_on_start", c.enable_on_start);
  c.enable_timeout = readMs(top, "enable_timeout_ms", c.enable_timeout);
  c.status_period = readMs(top, "status_period_ms", c.status_period);
  readSafety(top.map("safety"), dir, c, dof);
  // The planner plans with the torque loop's collaborative speed limit, so that the loop seldom
  // has to slow a plan near a person (and the slowed arm linger in their way).
  const SpeedSeparationConfig& ssm = c.torque_loop.speed_separation;
  mppi::PeopleSpeedCap& cap = c.planner.people_speed_cap;
  cap.distance_m = ssm.enabled ? ssm.collaborative_distance_m : 0.0;
  cap.speed_m_s = ssm.collaborative_speed_m_s;
  cap.deceleration_m_s2 = ssm.zone_deceleration_m_s2;
  cap.cap_retreat = ssm.cap_retreat;
  // Sampling the person is the planner's choice alone: the torque loop keeps the inflated capsules.
  const HumanUncertaintyConfig& hu = c.human.uncertainty;
  c.planner.person_draws.draws = hu.mode == HumanUncertaintyMode::kSample ? hu.draws : 0;
  c.planner.person_draws.clip_sigmas = hu.clip_sigmas;
  readFaultInjection(top.map("fault_injection"), c);
  return c;
}

}  // namespace cosmik::daemon
