// cosmikd's configuration: the shipped files load, and every kind of mistake is one error that
// names the key and the reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <regex>
#include <string>

#include "daemon/config/daemon_config.hpp"

namespace cosmik::daemon {
namespace {

namespace fs = std::filesystem;

std::string source(const std::string& rel) { return std::string(COSMIK_SOURCE_DIR) + "/" + rel; }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The simulated-arm config with `from` replaced by `to` (which must occur), written to a temp file.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = slurp(source("daemon/cosmikd_sim.yaml"));
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  const fs::path p = fs::temp_directory_path() / ("cosmikd_config_test_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

/// The simulated-arm config with the text from `begin` up to (not including) `end` replaced by
/// `to`; both must occur, `end` after `begin`.
std::string spliced(const std::string& begin, const std::string& end, const std::string& to) {
  std::string text = slurp(source("daemon/cosmikd_sim.yaml"));
  const auto from = text.find(begin);
  const auto until = from == std::string::npos ? from : text.find(end, from + begin.size());
  EXPECT_NE(until, std::string::npos) << begin << " ... " << end;
  if (until != std::string::npos) text.replace(from, until - from, to);
  const fs::path p = fs::temp_directory_path() / ("cosmikd_config_test_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

/// The error loading `path` gives ("" when it loads).
std::string errorOf(const std::string& path) {
  try {
    static_cast<void>(loadDaemonConfig(path));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DaemonConfig, ShippedFilesLoadWithTheirDocumentedValues) {
  const DaemonConfig prod = loadDaemonConfig(source("systemd/cosmikd.yaml"));
  EXPECT_EQ(prod.robot.model.dof(), 7);
  EXPECT_EQ(prod.arm.buses.at(0).uri, "socketcan:can0");
  EXPECT_TRUE(prod.require_rt);
  EXPECT_FALSE(prod.operator_channel.accept_enable_resume);
  EXPECT_EQ(prod.operator_channel.key_file, "/etc/cosmik/operator.key");
  EXPECT_FALSE(prod.arm.brakes);
  // Inputs from this host only, and from the estimator it names.
  EXPECT_TRUE(prod.lcm.accept_interfaces.empty());
  EXPECT_TRUE(prod.lcm.accept_peers.empty());
  ASSERT_EQ(prod.human.sources.size(), 1U);
  EXPECT_EQ(prod.human.max_future, std::chrono::milliseconds(5));
  EXPECT_EQ(prod.torque_thread.fifo_priority, 80);
  EXPECT_EQ(prod.torque_loop.missed_reply_limit, 5u);
  EXPECT_EQ(prod.lcm.url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(prod.lcm.rollouts_rate_hz, 0.0);  // the debug channel is off unless asked for
  EXPECT_EQ(prod.lcm.channels.rollouts, "COSMIK_ROLLOUTS");
  EXPECT_EQ(prod.planner.samples, 1000);
  EXPECT_EQ(prod.sample_budget.min_samples, 64);
  EXPECT_DOUBLE_EQ(prod.sample_budget.step_fraction, 0.75);

  // The VM's planner has fewer rollouts than the default floor: the floor follows it.
  const DaemonConfig vm = loadDaemonConfig(source("tests/hil/cosmikd_vcan.yaml"));
  EXPECT_EQ(vm.planner.samples, 32);
  EXPECT_EQ(vm.sample_budget.min_samples, 32);
  // Its planning steps take longer than the default 250 ms: plans go stale only with their horizon.
  EXPECT_EQ(vm.torque_loop.max_plan_age.count(), 0);
  EXPECT_EQ(prod.torque_loop.max_plan_age, std::chrono::milliseconds(250));
  // Plans from rest are sampled at their age; the VM's, whose planning steps take up to its
  // horizon and which has nobody near the arm, are followed from their start up to 800 ms old.
  EXPECT_EQ(prod.torque_loop.max_retime.count(), 0);
  EXPECT_EQ(vm.torque_loop.max_retime, std::chrono::milliseconds(800));

  const DaemonConfig sim = loadDaemonConfig(source("daemon/cosmikd_sim.yaml"));
  EXPECT_EQ(sim.arm.buses.at(0).uri, "loopback:cosmik-arm:0/2");
  EXPECT_FALSE(sim.require_rt);
  EXPECT_TRUE(sim.operator_channel.accept_enable_resume);
  // Relative to the file: the demo and the tests put a key beside their copy.
  EXPECT_EQ(sim.operator_channel.key_file, source("daemon/operator.key"));
  EXPECT_TRUE(sim.arm.brakes);
  ASSERT_EQ(sim.human.sources.size(), 1U);
  EXPECT_EQ(sim.human.sources[0].name, "cosmik-human");
  EXPECT_EQ(sim.torque_loop.pd_location, PdLocation::kMotor);
  EXPECT_EQ(sim.torque_loop.reference_timing, control::ReferenceTiming::kContinuous);
  // The motors' PD: every gain within its MIT field (the check's edge: kd_max 5 x 2^2 = 20).
  EXPECT_DOUBLE_EQ(sim.gains.kd_Nms_rad[0], 20.0);
  EXPECT_DOUBLE_EQ(sim.gains.kd_Nms_rad[4], 5.0);
  // kp for a damping ratio of at least 0.7 with those kd: j2 kd / (2 sqrt(kp I)) at I = 2.7.
  EXPECT_GE(sim.gains.kd_Nms_rad[1] / (2.0 * std::sqrt(sim.gains.kp_Nm_rad[1] * 2.7)), 0.7);
  // The host's PD sends no gains in the frames: the Panda defaults stay, beyond the motors' kd.
  EXPECT_EQ(prod.torque_loop.pd_location, PdLocation::kHost);
  EXPECT_DOUBLE_EQ(prod.gains.kd_Nms_rad[4], 30.0);
  EXPECT_EQ(sim.human.stale_policy, StaleHumanPolicy::kStop);
  // The contact guard is on everywhere, looking a stop plus a planning step ahead.
  EXPECT_DOUBLE_EQ(prod.contact_guard.window_s, 0.2);
  EXPECT_DOUBLE_EQ(prod.contact_guard.executed_s, 0.04);
  EXPECT_DOUBLE_EQ(sim.contact_guard.window_s, 0.2);
  // Human motion prediction too: extrapolated up to 0.3 s past now, from a fit over 8 frames.
  EXPECT_DOUBLE_EQ(prod.human.prediction.lookahead_s, 0.3);
  EXPECT_EQ(prod.human.prediction.window_frames, 8);
  EXPECT_DOUBLE_EQ(sim.human.prediction.lookahead_s, 0.3);
}

TEST(DaemonConfig, HumanUncertaintyIsReadAsWrittenAndSamplingReachesThePlannerOnly) {
  const DaemonConfig shipped = loadDaemonConfig(source("daemon/cosmikd_sim.yaml"));
  EXPECT_EQ(shipped.human.uncertainty.mode, HumanUncertaintyMode::kInflate);
  EXPECT_EQ(shipped.human.uncertainty.sigmas, 3.0);
  EXPECT_EQ(shipped.planner.person_draws.draws, 0);
  const DaemonConfig c = loadDaemonConfig(variant(
      "  stale_policy: stop",
      "  stale_policy: stop\n  uncertainty: {mode: sample, sigmas: 2.5, draws: 6, clip_sigmas: 1.5, residual_sigmas: 0.5}"));
  const HumanUncertaintyConfig& u = c.human.uncertainty;
  EXPECT_EQ(u.mode, HumanUncertaintyMode::kSample);
  EXPECT_EQ(u.sigmas, 2.5);
  EXPECT_EQ(u.draws, 6);
  EXPECT_EQ(u.clip_sigmas, 1.5);
  EXPECT_EQ(u.residual_sigmas, 0.5);
  EXPECT_EQ(c.planner.person_draws.draws, 6);
  EXPECT_EQ(c.planner.person_draws.clip_sigmas, 1.5);
}

TEST(DaemonConfig, PeersSourcesAndTheKeyAreReadAsWritten) {
  const std::string path = variant("human:\n  sources: [cosmik-human]",
                                   "lcm:\n  accept_from: {peers: [192.0.2.7, 10.1.2.3/16]}\n"
                                   "human:\n  sources: [cam0, {name: cam1, clock_offset_ms: -1.5}]");
  const DaemonConfig c = loadDaemonConfig(path);
  ASSERT_EQ(c.lcm.accept_peers.size(), 2U);
  EXPECT_EQ(c.lcm.accept_peers[0].address, 0xC0000207u);
  EXPECT_EQ(c.lcm.accept_peers[0].mask, 0xFFFFFFFFu);
  EXPECT_EQ(c.lcm.accept_peers[1].address, 0x0A010000u);  // the host bits cleared
  EXPECT_EQ(c.lcm.accept_peers[1].mask, 0xFFFF0000u);
  ASSERT_EQ(c.human.sources.size(), 2U);
  EXPECT_EQ(c.human.sources[0].name, "cam0");
  EXPECT_EQ(c.human.sources[0].clock_offset.count(), 0);
  EXPECT_EQ(c.human.sources[1].name, "cam1");
  EXPECT_EQ(c.human.sources[1].clock_offset.count(), -1500);
  EXPECT_EQ(c.operator_channel.key_file, (std::filesystem::path(path).parent_path() / "operator.key").string());
}

TEST(DaemonConfig, EveryMistakeNamesItsKey) {
  struct Case {
    std::string from, to, expected;  // expected: regex on the message
  };
  const std::vector<Case> cases = {
      {"robot: panda", "robot: nosuchrobot", "robot: .*nosuchrobot"},
      {"  priority: 80 ", "  priority: high ", "torque_loop.priority: expected a whole number, got 'high'"},
      {"  priority: 80 ", "  priority: 120 ", "torque_loop.priority: must be 0 .* or 1..99"},
      {"  pd_location: motor", "  pd_location: motor\n  missed_reply_limit: 0", "torque_loop.missed_reply_limit: must be >= 1"},
      {"  pd_location: motor", "  pd_location: elsewhere", "torque_loop.pd_location: expected one of host, motor"},
      {"  pd_location: motor", "  pd_location: motor\n  reference: later",
       "torque_loop.reference: expected one of continuous, hold_first_stage"},
      // With the PD on the motors a gain beyond the MIT field would be clamped by the motor.
      {"kd_Nms_rad: [20, 20, 20, 20, 5, 5, 5]", "kd_Nms_rad: [20, 20, 20, 20, 30, 5, 5]",
       "torque_loop.gains.kd_Nms_rad: joint 5 \\(panda_joint5\\): 30 does not fit its motor's MIT field "
       "\\(pd_location motor\\): the motor takes 0..5 "},
      {"kp_Nm_rad: [100, 75, 140, 180, 120, 120, 50]", "kp_Nm_rad: [100, 75, 140, 2001, 120, 120, 50]",
       "torque_loop.gains.kp_Nm_rad: joint 4 \\(panda_joint4\\): 2001 .* 0..2000 \\(kp_min..kp_max 0..500 x gear_ratio\\^2 4\\)"},
      {"  gains:\n    kp_Nm_rad: [100, 75, 140, 180, 120, 120, 50]\n    kd_Nms_rad: [20, 20, 20, 20, 5, 5, 5]\n", "",
       "torque_loop.gains.kd_Nms_rad: joint 1 \\(panda_joint1\\): 50 \\(the default\\) does not fit"},
      {"planner:\n  mppi:", "planner:\n  contact_guard: {window_s: 1.5}\n  mppi:",
       "planner.contact_guard.window_s: must be within the plan's horizon \\(mppi.horizon x dt_s = 1.0"},
      {"planner:\n  mppi:", "planner:\n  contact_guard: {window_ms: 100}\n  mppi:", "planner.contact_guard.window_ms: unknown key"},
      {"planner:\n  mppi:", "planner:\n  contact_guard: {executed_s: -0.1}\n  mppi:", "planner.contact_guard.executed_s: "},
      {"  stale_policy: stop", "  stale_policy: ignore", "human.stale_policy: expected one of stop, inflate"},
      {"  stale_policy: stop", "  stale_polcy: stop", "human.stale_polcy: unknown key"},
      {"  stale_policy: stop", "  stale_policy: stop\n  prediction: {copies: 2}", "human.prediction.copies: unknown key"},
      {"  stale_policy: stop", "  stale_policy: stop\n  prediction: {radius_growth_m_s: -0.5}",
       "human.prediction.radius_growth_m_s: "},
      {"  stale_policy: stop", "  stale_policy: stop\n  prediction: {rest_radius_growth_m_s: -0.1}",
       "human.prediction.rest_radius_growth_m_s: "},
      {"  stale_policy: stop", "  stale_policy: stop\n  prediction: {lookahead_s: 2.5}", "human.prediction.lookahead_s: must be at most 1 s"},
      {"  stale_policy: stop", "  stale_policy: stop\n  prediction: {window_frames: 2}", "human.prediction.window_frames: must be in \\[3, 30\\]"},
      {"  stale_policy: stop", "  stale_policy: stop\n  prediction: {horizon_s: 0.2}", "human.prediction.horizon_s: unknown key"},
      {"  stale_policy: stop", "  stale_policy: stop\n  uncertainty: {mode: guess}",
       "human.uncertainty.mode: expected one of inflate, sample"},
      {"  stale_policy: stop", "  stale_policy: stop\n  uncertainty: {mode: sample, draws: 0}",
       "human.uncertainty.draws: must be in \\[1, 64\\]"},
      {"  stale_policy: stop", "  stale_policy: stop\n  uncertainty: {sigmas: -1}", "human.uncertainty.sigmas: "},
      {"  stale_policy: stop", "  stale_policy: stop\n  uncertainty: {clip_sigmas: 0}", "human.uncertainty.clip_sigmas: "},
      {"  stale_policy: stop", "  stale_policy: stop\n  uncertainty: {residual_sigmas: 11}",
       "human.uncertainty.residual_sigmas: must be in \\[0, 10\\]"},
      {"  stale_policy: stop", "  stale_policy: stop\n  uncertainty: {copies: 8}", "human.uncertainty.copies: unknown key"},
      {"require_rt: false", "require_rt: maybe", "require_rt: expected true or false"},
      {"  accept_enable_resume: true", "  accept_enable_resume: [1]", "operator.accept_enable_resume: expected true or false, got a list"},
      {"operator:\n", "accept_remote_commands: true\noperator:\n", "accept_remote_commands: unknown key"},
      {"  key_file: operator.key", "  key_file: \"\"", "operator.key_file: must not be empty"},
      {"  key_file: operator.key", "  key_file: operator.key\n  max_age_ms: 0", "operator.max_age_ms: must be > 0"},
      {"  sources: [cosmik-human]", "  sources: []", "human.sources: expected a list of at least one estimator"},
      {"  sources: [cosmik-human]", "  sources: [cam0, cam0]", "human.sources\\[1\\].name: 'cam0' is listed twice"},
      {"  sources: [cosmik-human]", "  sources: [{name: cam0, clock_offset_ms: 20000}]", "human.sources\\[0\\].clock_offset_ms: beyond 10 s"},
      {"  sources: [cosmik-human]", "  sources: [{name: cam0, offset: 1}]", "human.sources\\[0\\].offset: unknown key"},
      {"human:\n", "lcm:\n  accept_from: {peers: [192.0.2.300]}\nhuman:\n", "lcm.accept_from.peers: '192.0.2.300' is not an IPv4 address"},
      {"human:\n", "lcm:\n  accept_from: {peers: [192.0.2.0/33]}\nhuman:\n", "lcm.accept_from.peers: '192.0.2.0/33': the prefix length"},
      {"human:\n", "lcm:\n  accept_from: {interfaces: [lo]}\nhuman:\n", "lcm.accept_from.interfaces: 'lo': this host is always accepted"},
      {"human:\n", "lcm:\n  accept_from: {hosts: [a]}\nhuman:\n", "lcm.accept_from.hosts: unknown key"},
      {"  reply_deadline_us: 800", "  reply_deadline_us: 800\n  brakes: maybe", "arm.brakes: "},
      {"    - {joint: panda_joint7, bus: arm0, command_id: 0x07, reply_id: 0x17, model: DM4340}\n", "",
       "arm.motors: 6 motors for a robot with 7 joints"},
      {"command_id: 0x07, reply_id: 0x17", "command_id: 0x06, reply_id: 0x17", "arm.motors\\[6\\].command_id"},
      {"bus: arm0, command_id: 0x07", "bus: arm9, command_id: 0x07", "arm.motors\\[6\\].bus"},
      {"command_id: 0x07, reply_id: 0x17", "command_id: 0x07, reply_id: 0x16",
       "arm.motors\\[6\\].reply_id: duplicated \\(also motors\\[5\\]\\)"},
      {"  buses:\n    - {name: arm0, uri: \"loopback:cosmik-arm:0/2\", bitrate: 1000000, data_bitrate: 5000000}\n",
       "  buses: {name: arm0, uri: \"loopback:cosmik-arm:0/2\"}\n", "arm.buses: expected a list, got a map"},
      {"human:\n", "human:\n  box: {min_m: [0, 0, 0], max_m: [1, -1, 1]}\n", "human.box.max_m: must exceed min_m"},
      {"human:\n", "human:\n  max_age_ms: -5\n", "human.max_age_ms: must be > 0"},
      {"    samples: 1000", "    samples: 0", "planner.mppi.samples"},
      {"planner:\n", "planner:\n  priority: 90\n", "planner.priority: must be below the torque thread's \\(80\\)"},
      {"planner:\n", "planner:\n  step_budget_fraction: 1.5\n", "planner.step_budget_fraction: must be in \\(0, 1\\]"},
      {"planner:\n", "planner:\n  min_samples: 0\n", "planner.min_samples: must be in \\[1, mppi.samples = 1000\\]"},
      {"planner:\n", "planner:\n  min_samples: 1200\n", "planner.min_samples: must be in \\[1, mppi.samples = 1000\\]"},
      {"human:\n", "planner:\n  priority: 0\nhuman:\n", "planner: given twice"},
      {"human:\n", "human:\n  body_model: {min_confidence: 2}\n", "human.body_model.min_confidence"},
      {"human:\n", "lcm:\n  robot_state_rate_hz: 50\nhuman:\n", "lcm.robot_state_rate_hz: must be in \\[100, 1000\\]"},
      {"human:\n", "lcm:\n  rollouts_rate_hz: 50\nhuman:\n", "lcm.rollouts_rate_hz: must be in \\[0, 10\\]"},
      {"human:\n", "lcm:\n  rollouts_rate_hz: -1\nhuman:\n", "lcm.rollouts_rate_hz: must be in \\[0, 10\\]"},
      {"human:\n", "lcm:\n  channels: {rollouts: \"\"}\nhuman:\n", "lcm.channels.rollouts: channel name must not be empty"},
      {"human:\n", "scene:\n  capsules: [{p0_m: [0, 0, 0], p1_m: [1, 0], radius_m: 0.1}]\nhuman:\n",
       "scene.capsules\\[0\\].p1_m: expected a list of 3 numbers"},
      {"human:\n", "scene:\n  boxes: [{center_m: [0, 0, 0], half_extents_m: [1, 1, 1], quat_wxyz: [2, 0, 0, 0]}]\nhuman:\n",
       "scene.boxes\\[0\\].quat_wxyz: expected a unit quaternion"},
      {"{joint: panda_joint7, bus: arm0", "{joint: panda_joint6, bus: arm0",
       "arm.motors\\[6\\].joint: 'panda_joint6', but joint 7 of the robot is 'panda_joint7'"},
      {"require_rt: false", "require_rt: false\nfault_injection: {planner: explode}",
       "fault_injection.planner: expected one of none, stall, crash, nan_plan"},
      {"require_rt: false", "require_rt: false\nfault_injection: {planner: crash, at_plan: 0}", "fault_injection.at_plan: must be >= 1"},
      // A list as a key inside a section another module's loader reads: still invalid_argument.
      {"  period_us: 1000", "  [period_us]: 1000", "arm: expected plain keys, got a list as a key"},
      // A key given twice, at every depth: YAML would keep one of the two without a word.
      {"  priority: 80 ", "  priority: 70\n  priority: 80 ", "torque_loop.priority: given twice"},
      {"    samples: 1000", "    samples: 500\n    samples: 1000", "planner.mppi.samples: given twice"},
      {"  period_us: 1000", "  period_us: 1000\n  period_us: 2000", "arm.period_us: given twice"},
      {"human:\n", "human:\n  body_model: {hold_max_s: 0.1, hold_max_s: 0.2}\n", "human.body_model.hold_max_s: given twice"},
      {"human:\n", "scene:\n  spheres: [{center_m: [0, 0, 0], radius_m: 0.1, radius_m: 0.2}]\nhuman:\n",
       "scene.spheres\\[0\\].radius_m: given twice"},
  };
  for (const Case& c : cases) {
    const std::string path = variant(c.from, c.to);
    const std::string e = errorOf(path);
    EXPECT_TRUE(std::regex_search(e, std::regex(c.expected))) << "edit '" << c.to << "' gave: '" << e << "'";
    // The message starts with the file, so a user knows which one to fix.
    EXPECT_EQ(e.rfind(path, 0), 0u) << e;
    fs::remove(path);
  }
}

/// One edit of the simulated-arm config and the error it must give: the text from `begin` up to
/// `end` (or `begin` alone when `end` is empty) becomes `to`.
struct ConfigRow {
  const char* name;  // the gtest case name
  const char* begin;
  const char* end;
  const char* to;
  const char* expected;  // the message after "<file>: "
};

void PrintTo(const ConfigRow& r, std::ostream* os) { *os << r.name; }

class ConfigRowTest : public ::testing::TestWithParam<ConfigRow> {};

TEST_P(ConfigRowTest, RefusedNamingTheKeyAndTheReason) {
  const ConfigRow& r = GetParam();
  const std::string path = *r.end == '\0' ? variant(r.begin, r.to) : spliced(r.begin, r.end, r.to);
  const std::string e = errorOf(path);
  EXPECT_EQ(e.rfind(path + ": " + r.expected, 0), 0u) << "expected '" << path << ": " << r.expected << "...', got '" << e << "'";
  fs::remove(path);
}

std::string rowName(const ::testing::TestParamInfo<ConfigRow>& info) { return info.param.name; }

// Every key without a default, removed one at a time. `robot` is not here: it defaults to the
// shipped panda. A motor's `joint` defaults to "" (a name for messages only).
const ConfigRow kRequiredKeys[] = {
    {"arm", "\narm:\n", "\ntorque_loop:", "\n", "arm: required"},
    {"arm_buses", "  buses:\n", "  motors:", "", "arm.buses: required"},
    {"arm_buses_name", "{name: arm0, uri:", "", "{uri:", "arm.buses[0].name: required"},
    {"arm_motors", "  motors:\n", "\ntorque_loop:", "", "arm.motors: required"},
    {"arm_motors_bus", "panda_joint7, bus: arm0, ", "", "panda_joint7, ", "arm.motors[6].bus: required"},
    {"arm_motors_command_id", "command_id: 0x07, ", "", "", "arm.motors[6].command_id: required"},
    {"arm_motors_reply_id", "reply_id: 0x17, ", "", "", "arm.motors[6].reply_id: required"},
    {"arm_motors_model", "reply_id: 0x17, model: DM4340", "", "reply_id: 0x17",
     "arm.motors[6].model: required (give a model or custom ranges)"},
    {"scene_capsules_p0_m", "human:\n", "", "scene:\n  capsules: [{p1_m: [1, 0, 0], radius_m: 0.1}]\nhuman:\n",
     "scene.capsules[0].p0_m: required"},
    {"scene_capsules_p1_m", "human:\n", "", "scene:\n  capsules: [{p0_m: [1, 0, 0], radius_m: 0.1}]\nhuman:\n",
     "scene.capsules[0].p1_m: required"},
    {"scene_capsules_radius_m", "human:\n", "", "scene:\n  capsules: [{p0_m: [0, 0, 0], p1_m: [1, 0, 0]}]\nhuman:\n",
     "scene.capsules[0].radius_m: required"},
    {"scene_spheres_center_m", "human:\n", "", "scene:\n  spheres: [{radius_m: 0.1}]\nhuman:\n",
     "scene.spheres[0].center_m: required"},
    {"scene_spheres_radius_m", "human:\n", "", "scene:\n  spheres: [{center_m: [0, 0, 0]}]\nhuman:\n",
     "scene.spheres[0].radius_m: required"},
    {"scene_boxes_center_m", "human:\n", "", "scene:\n  boxes: [{half_extents_m: [1, 1, 1]}]\nhuman:\n",
     "scene.boxes[0].center_m: required"},
    {"scene_boxes_half_extents_m", "human:\n", "", "scene:\n  boxes: [{center_m: [0, 0, 0]}]\nhuman:\n",
     "scene.boxes[0].half_extents_m: required"},
};
INSTANTIATE_TEST_SUITE_P(RequiredKeyMissing, ConfigRowTest, ::testing::ValuesIn(kRequiredKeys), rowName);

// The arm section's lists and maps given as another kind of node.
const ConfigRow kArmWrongTypes[] = {
    {"arm_is_a_list", "\narm:\n", "\ntorque_loop:", "\narm: [period_us, buses, motors]\n", "arm: expected a map, got a list"},
    {"arm_motors_is_a_map", "  motors:\n", "\ntorque_loop:", "  motors: {joint: panda_joint1, bus: arm0}\n",
     "arm.motors: expected a list, got a map"},
    {"arm_motors_entry_is_a_list", "    - {joint: panda_joint7, bus: arm0, command_id: 0x07, reply_id: 0x17, model: DM4340}", "",
     "    - [panda_joint7, arm0, 0x07, 0x17, DM4340]", "arm.motors[6]: expected a map, got a list"},
};
INSTANTIATE_TEST_SUITE_P(ArmWrongType, ConfigRowTest, ::testing::ValuesIn(kArmWrongTypes), rowName);

/// A copy of the shipped panda robot (YAML + URDF, no meshes) in `dir`, its URDF edited by
/// replacing `from` with `to` (which must occur); returns the robot YAML's path.
std::string pandaCopy(const fs::path& dir, const std::string& from, const std::string& to) {
  fs::create_directories(dir);
  fs::copy_file(source("planner/robots/panda/panda.yaml"), dir / "panda.yaml", fs::copy_options::overwrite_existing);
  std::string urdf = slurp(source("planner/robots/panda/panda.urdf"));
  const auto pos = urdf.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) urdf.replace(pos, from.size(), to);
  std::ofstream(dir / "panda.urdf") << urdf;
  return (dir / "panda.yaml").string();
}

constexpr const char* kJoint4Limits = R"(<limit lower="-3.0718" upper="-0.0698")";
constexpr const char* kJoint4Swapped = R"(<limit lower="-0.0698" upper="-3.0718")";

TEST(DaemonConfig, InvertedJointLimitsInTheRobotAreRefusedNamingTheJoint) {
  const fs::path dir = fs::temp_directory_path() / ("cosmikd_config_test_robot_" + std::to_string(::getpid()));
  // The unedited copy loads: the refusal below comes from the swap, not from the copy.
  const std::string intact = variant("robot: panda", "robot: " + pandaCopy(dir, kJoint4Limits, kJoint4Limits));
  EXPECT_EQ(errorOf(intact), "");
  fs::remove(intact);

  const std::string robot = pandaCopy(dir, kJoint4Limits, kJoint4Swapped);
  const std::string path = variant("robot: panda", "robot: " + robot);
  try {
    static_cast<void>(loadDaemonConfig(path));
    ADD_FAILURE() << "loaded a robot whose panda_joint4 has lower > upper";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path + ": robot: " + (dir / "panda.urdf").string() + ": ", 0), 0u) << m;
    EXPECT_NE(m.find("joint 'panda_joint4' limit: lower must be < upper"), std::string::npos) << m;
  }
  fs::remove(path);
  fs::remove_all(dir);
}

// cosmikd --check-config refuses a motor range the motor does not have and a joint limit that runs
// past its motor's range, each with the field named: the motor's (arm.motors[i].ranges.*).
TEST(DaemonConfig, AJointLimitBeyondItsMotorsRangeAndAWrongMotorRangeAreRefused) {
  const std::string wrong_range = variant("reply_id: 0x15, model: DM4340}", "reply_id: 0x15, model: DM4340, ranges: {t_max_nm: 40}}");
  EXPECT_EQ(errorOf(wrong_range),
            wrong_range + ": arm.motors[4].ranges.t_max_nm: 40 N m is beyond the DM4340's own torque limit (TMAX 28 N m)");
  fs::remove(wrong_range);

  // The Panda's joint 1 at 120 N m: 60 N m at its 2:1 DM8009 (54 N m).
  const fs::path dir = fs::temp_directory_path() / ("cosmikd_config_test_effort_" + std::to_string(::getpid()));
  const std::string robot = pandaCopy(dir, R"(effort="87")", R"(effort="120")");
  const std::string path = variant("robot: panda", "robot: " + robot);
  EXPECT_EQ(errorOf(path), path + ": arm.motors[0].ranges.t_max_nm: joint 1 (panda_joint1): effort limit 120 N m / "
                                  "gear_ratio 2 = 60 N m at the motor, beyond its range +-54 N m");
  fs::remove(path);
  fs::remove_all(dir);
}

// The simulated OpenArm: its robot, its motors, its plant (read for cosmik-simarm and the bench).
TEST(DaemonConfig, TheOpenArmSimulatedArmLoadsWithItsPlant) {
  const DaemonConfig c = loadDaemonConfig(source("daemon/cosmikd_openarm_sim.yaml"));
  EXPECT_EQ(c.robot.model.joints.at(0).name, "openarm_joint1");
  ASSERT_EQ(c.arm.motors.size(), 7u);
  EXPECT_EQ(c.arm.motors[6].reply_id, 0x17u);
  ASSERT_EQ(c.plant.armature_kgm2.size(), 7u);
  EXPECT_DOUBLE_EQ(c.plant.armature_kgm2[2], 0.032);
  EXPECT_DOUBLE_EQ(c.plant.damping_Nms_rad[4], 0.05);
  EXPECT_DOUBLE_EQ(c.plant.frictionloss_Nm[0], 0.4);
  ASSERT_EQ(c.plant.q0_rad.size(), 7u);
  // Gains inside the Damiao MIT fields at gear ratio 1 (kd 0..5).
  for (int j = 0; j < 7; ++j) EXPECT_LE(c.gains.kd_Nms_rad[static_cast<std::size_t>(j)], 5.0) << j;
  // Without a plant map the defaults stay (the Panda's simulated arm).
  EXPECT_EQ(loadDaemonConfig(source("daemon/cosmikd_sim.yaml")).plant.armature_kgm2, sim::PlantConfig{}.armature_kgm2);

  const std::string bad = [] {
    std::string text = slurp(source("daemon/cosmikd_openarm_sim.yaml"));
    const std::string key = "  armature_kgm2: [";
    text.replace(text.find(key), key.size(), key + "1, ");
    const fs::path p = fs::temp_directory_path() / ("cosmikd_openarm_plant_test_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(p) << text;
    return p.string();
  }();
  EXPECT_EQ(errorOf(bad), bad + ": plant.armature_kgm2: expected 7 values (one per joint) or [], got 8");
  fs::remove(bad);
}

TEST(DaemonConfig, FaultInjectionIsRefusedAgainstRealMotors) {
  std::string text = slurp(source("daemon/cosmikd_sim.yaml"));
  const std::string loopback = "uri: \"loopback:cosmik-arm:0/2\"";
  ASSERT_NE(text.find(loopback), std::string::npos);
  text += "fault_injection: {planner: crash, at_plan: 10}\n";
  const fs::path p = fs::temp_directory_path() / ("cosmikd_config_test_fi_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  const DaemonConfig sim = loadDaemonConfig(p.string());
  EXPECT_EQ(sim.fault_injection.planner, PlannerFault::kCrash);
  EXPECT_EQ(sim.fault_injection.at_plan, 10);
  text.replace(text.find(loopback), loopback.size(), "uri: \"socketcan:can0\"");
  std::ofstream(p) << text;
  EXPECT_NE(errorOf(p.string()).find("fault_injection.planner: fault injection runs only against the simulated arm"), std::string::npos)
      << errorOf(p.string());
  fs::remove(p);
}

TEST(DaemonConfig, MissingFileAndMissingArmAreClearErrors) {
  EXPECT_NE(errorOf("/nonexistent/cosmikd.yaml").find("cannot read the file"), std::string::npos);
  const fs::path p = fs::temp_directory_path() / "cosmikd_config_test_noarm.yaml";
  std::ofstream(p) << "robot: panda\n";
  EXPECT_NE(errorOf(p.string()).find("arm: required"), std::string::npos);
  std::ofstream(p) << "robot: panda\narm: [\n";
  EXPECT_NE(errorOf(p.string()).find("not valid YAML"), std::string::npos);
  fs::remove(p);
}

TEST(DaemonConfig, StaticSceneIsReadInTheWorldFrame) {
  const std::string path = variant("human:\n",
                                   "scene:\n  capsules: [{p0_m: [0.5, 0, 0], p1_m: [0.5, 0, 0.3], radius_m: 0.05}]\n"
                                   "  spheres: [{center_m: [0.3, 0.3, 0.2], radius_m: 0.1}]\n"
                                   "  boxes: [{center_m: [0.6, -0.2, 0.1], half_extents_m: [0.1, 0.2, 0.05], quat_wxyz: [0.7071068, 0, 0, 0.7071068]}]\n"
                                   "human:\n");
  const DaemonConfig c = loadDaemonConfig(path);
  ASSERT_EQ(c.static_scene.capsules.size(), 1u);
  EXPECT_DOUBLE_EQ(c.static_scene.capsules[0].p1.z(), 0.3);
  ASSERT_EQ(c.static_scene.spheres.size(), 1u);
  EXPECT_DOUBLE_EQ(c.static_scene.spheres[0].radius, 0.1);
  ASSERT_EQ(c.static_scene.boxes.size(), 1u);
  // 90 degrees about z: the box's x axis points along world y.
  EXPECT_NEAR((c.static_scene.boxes[0].X_frame_box.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-6);
  fs::remove(path);
}

TEST(DaemonConfig, ContactDetectionIsReadAndEveryMistakeNamesItsKey) {
  // The documented reference config carries the defaults.
  const DaemonConfig prod = loadDaemonConfig(source("systemd/cosmikd.yaml"));
  const ContactDetectorConfig defaults;
  EXPECT_TRUE(prod.torque_loop.contact.enabled);
  EXPECT_DOUBLE_EQ(prod.torque_loop.contact.observer_gain_per_s, defaults.observer_gain_per_s);
  for (int j = 0; j < 7; ++j)
    EXPECT_DOUBLE_EQ(prod.torque_loop.contact.threshold_Nm[static_cast<std::size_t>(j)],
                     defaults.threshold_Nm[static_cast<std::size_t>(j)]) << "joint " << j + 1;
  EXPECT_EQ(prod.torque_loop.contact.min_cycles_above, defaults.min_cycles_above);
  EXPECT_EQ(prod.torque_loop.contact.reaction, ContactReaction::kStopAndHold);

  // The simulated arm's config has a contact section of its own: replaced whole.
  const auto contact = [](const std::string& section) { return spliced("  contact:\n", "  plausibility:", "  contact:\n" + section); };
  const std::string given = contact("    enabled: false\n    observer_gain_per_s: 80\n"
                                    "    threshold_Nm: [3, 3, 3, 3, 2, 2, 2]\n    min_cycles_above: 5\n"
                                    "    reaction: yield\n");
  const DaemonConfig c = loadDaemonConfig(given);
  EXPECT_FALSE(c.torque_loop.contact.enabled);
  EXPECT_DOUBLE_EQ(c.torque_loop.contact.observer_gain_per_s, 80.0);
  EXPECT_DOUBLE_EQ(c.torque_loop.contact.threshold_Nm[0], 3.0);
  EXPECT_DOUBLE_EQ(c.torque_loop.contact.threshold_Nm[6], 2.0);
  EXPECT_EQ(c.torque_loop.contact.min_cycles_above, 5);
  EXPECT_EQ(c.torque_loop.contact.reaction, ContactReaction::kYield);
  fs::remove(given);

  const std::vector<std::pair<std::string, std::string>> mistakes = {
      {"enabled: maybe", "safety.contact.enabled: expected true or false"},
      {"observer_gain_per_s: 0", "safety.contact.observer_gain_per_s: must be > 0"},
      {"observer_gain_per_s: 5000", "safety.contact.observer_gain_per_s: must be at most the loop rate \\(1000 /s\\)"},
      {"threshold_Nm: [1, 1, 1]", "safety.contact.threshold_Nm: expected 7 values \\(one per joint\\), got 3"},
      {"threshold_Nm: [1, 1, 1, 0, 1, 1, 1]", "safety.contact.threshold_Nm: joint 4: must be finite and > 0"},
      {"min_cycles_above: 0", "safety.contact.min_cycles_above: must be >= 1"},
      {"reaction: flee", "safety.contact.reaction: expected one of stop_and_hold, yield"},
      {"threshold: [1, 1, 1, 1, 1, 1, 1]", "safety.contact.threshold: unknown key"},
  };
  for (const auto& [line, expected] : mistakes) {
    const std::string path = contact("    " + line + "\n");
    const std::string e = errorOf(path);
    EXPECT_TRUE(std::regex_search(e, std::regex(expected))) << "'" << line << "' gave: '" << e << "'";
    EXPECT_EQ(e.rfind(path, 0), 0u) << e;
    fs::remove(path);
  }
}

/// The simulated-arm config with its safety.plausibility section (the lines under
/// `plausibility:`, up to `black_box:`) replaced by `section`, written to a temp file.
std::string plausibility(const std::string& section) {
  return spliced("  plausibility:\n", "  black_box:", "  plausibility:\n" + section);
}

// safety.plausibility: the shipped files' values, every key read as written, and each mistake one
// error naming the key and the reason.
TEST(PlausibilityConfigYaml, TheShippedFilesCarryTheDefaultsAndTheSimulatedArmKeepsItsPoseBesideTheConfig) {
  const DaemonConfig prod = loadDaemonConfig(source("systemd/cosmikd.yaml"));
  const PlausibilityConfig defaults;
  const PlausibilityConfig& p = prod.torque_loop.plausibility;
  EXPECT_DOUBLE_EQ(p.jump_tolerance_rad, defaults.jump_tolerance_rad);
  EXPECT_EQ(p.jump_timing_slack, defaults.jump_timing_slack);
  EXPECT_EQ(p.frozen_window, defaults.frozen_window);
  EXPECT_DOUBLE_EQ(p.frozen_band_rad, defaults.frozen_band_rad);
  EXPECT_DOUBLE_EQ(p.frozen_min_reference_motion_rad, defaults.frozen_min_reference_motion_rad);
  EXPECT_DOUBLE_EQ(p.start_pose_tolerance_rad, defaults.start_pose_tolerance_rad);
  EXPECT_EQ(p.last_pose_file, "") << "the production arm has no brakes";
  EXPECT_FALSE(p.expected_start_q_rad) << "filled by cosmikd from the file, not by the config";

  const DaemonConfig sim = loadDaemonConfig(source("daemon/cosmikd_sim.yaml"));
  EXPECT_EQ(sim.torque_loop.plausibility.last_pose_file, source("daemon/last_pose.yaml"));
}

TEST(PlausibilityConfigYaml, EveryKeyIsReadAsWritten) {
  const std::string path = plausibility("    jump_tolerance_rad: 0.004\n"
                                        "    jump_timing_slack_us: 0\n"
                                        "    frozen_window_ms: 150\n"
                                        "    frozen_band_rad: 0.001\n"
                                        "    frozen_min_reference_motion_rad: 0.08\n"
                                        "    start_pose_tolerance_rad: 0.02\n"
                                        "    last_pose_file: /var/lib/cosmik/last_pose.yaml\n");
  const DaemonConfig c = loadDaemonConfig(path);
  const PlausibilityConfig& p = c.torque_loop.plausibility;
  EXPECT_DOUBLE_EQ(p.jump_tolerance_rad, 0.004);
  EXPECT_EQ(p.jump_timing_slack.count(), 0);
  EXPECT_EQ(p.frozen_window, std::chrono::milliseconds(150));
  EXPECT_DOUBLE_EQ(p.frozen_band_rad, 0.001);
  EXPECT_DOUBLE_EQ(p.frozen_min_reference_motion_rad, 0.08);
  EXPECT_DOUBLE_EQ(p.start_pose_tolerance_rad, 0.02);
  EXPECT_EQ(p.last_pose_file, "/var/lib/cosmik/last_pose.yaml");
  // Relative: beside the config; empty: not kept.
  const std::string rel = plausibility("    last_pose_file: state/../pose.yaml\n");
  EXPECT_EQ(loadDaemonConfig(rel).torque_loop.plausibility.last_pose_file,
            (fs::path(rel).parent_path() / "pose.yaml").string());
  EXPECT_EQ(loadDaemonConfig(plausibility("    last_pose_file: \"\"\n")).torque_loop.plausibility.last_pose_file, "");
  fs::remove(path);
}

TEST(PlausibilityConfigYaml, EveryMistakeNamesItsKeyAndTheReason) {
  const std::string key = "safety.plausibility.";
  struct Case {
    std::string section, expected;
  } cases[] = {
      {"    jump_tolerance_rad: 0\n", key + "jump_tolerance_rad: "},
      {"    jump_tolerance_rad: wide\n", key + "jump_tolerance_rad: expected a number"},
      {"    jump_timing_slack_us: -1\n", key + "jump_timing_slack_us: "},
      {"    frozen_window_ms: 0\n", key + "frozen_window_ms: "},
      {"    frozen_band_rad: -0.1\n", key + "frozen_band_rad: "},
      {"    frozen_band_rad: 0.06\n", key + "frozen_band_rad: must be below frozen_min_reference_motion_rad"},
      {"    frozen_min_reference_motion_rad: .nan\n", key + "frozen_min_reference_motion_rad: "},
      {"    start_pose_tolerance_rad: 0\n", key + "start_pose_tolerance_rad: "},
      {"    last_pose_file: [a]\n", key + "last_pose_file: "},
      {"    jump_tolerence_rad: 0.003\n", key + "jump_tolerence_rad"},
  };
  for (const Case& c : cases) {
    const std::string path = plausibility(c.section);
    const std::string e = errorOf(path);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.section << " gave: " << e;
    fs::remove(path);
  }
  // Without brakes the arm falls away from the pose written after the motors are off (the
  // simulated arm's config keeps it in last_pose.yaml, see above).
  const std::string path = variant("  brakes: true", "  brakes: false");
  const std::string e = errorOf(path);
  EXPECT_NE(e.find(key + "last_pose_file: needs arm.brakes: true"), std::string::npos) << e;
  fs::remove(path);
}

}  // namespace
}  // namespace cosmik::daemon
