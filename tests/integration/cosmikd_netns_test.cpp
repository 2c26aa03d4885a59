// cosmikd end to end: the daemon, the simulated arm (cosmik-simarm on the loopback CAN bus) and a
// simulated person (cosmik-human) as separate processes, talking LCM inside a private network
// namespace. What DESIGN §5 promises a user, observed from the outside: goals reached around a
// moving person without contact, the stale-human reaction, a controlled stop on SIGTERM, and
// loops that stay on time under malformed input and a 10 kHz flood.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <random>
#include <thread>

#include <nlohmann/json.hpp>

#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/scene_t.hpp"
#include "tests/integration/cosmikd_stack.hpp"
#include "tests/support/private_netns.hpp"

namespace cosmik::test {
namespace {

using namespace std::chrono_literals;

constexpr std::int8_t kTracking = robot_state_t::MODE_TRACKING;
constexpr std::int8_t kDisabled = robot_state_t::MODE_DISABLED;
constexpr std::int8_t kHold = robot_state_t::MODE_HOLD;
constexpr std::int8_t kFault = robot_state_t::MODE_FAULT;

std::int64_t wallUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

goal_t poseGoal(std::int64_t id, double x, double y, double z) {
  goal_t g;
  g.utime = wallUs();
  g.goal_id = id;
  g.type = goal_t::TYPE_EE_POSE;
  g.frame_id = "world";
  g.p_frame_ee_m[0] = x;
  g.p_frame_ee_m[1] = y;
  g.p_frame_ee_m[2] = z;
  g.quat_frame_ee_wxyz[0] = 0.0;
  g.quat_frame_ee_wxyz[1] = 1.0;
  g.quat_frame_ee_wxyz[2] = 0.0;
  g.quat_frame_ee_wxyz[3] = 0.0;
  g.position_tolerance_m = 0.025;
  g.orientation_tolerance_rad = 0.15;
  g.n_joints = 0;
  g.joint_tolerance_rad = 0.0;
  return g;
}

/// Publishes `goal` until the daemon's status acknowledges it.
bool sendGoal(DaemonObserver& obs, const goal_t& goal) {
  for (int i = 0; i < 20; ++i) {
    obs.lcm().publish("COSMIK_GOAL", &goal);
    if (obs.waitForStatus([&](const status_t& s) { return s.goal_id == goal.goal_id; }, 250ms)) return true;
  }
  return false;
}

StackOptions withPerson(const std::string& script) {
  StackOptions o;
  o.human_script = script;
  return o;
}

bool running(const DaemonObserver& obs) {
  return obs.waitForStatus([](const status_t& s) { return s.phase == +status_t::PHASE_RUNNING; }, 20s);
}

/// The first recorded state at or after t_s, and every state from there on.
std::vector<StateRecord> since(const std::vector<StateRecord>& states, double t_s) {
  std::vector<StateRecord> out;
  for (const StateRecord& s : states)
    if (s.t_s >= t_s) out.push_back(s);
  return out;
}

TEST(CosmikdNetns, ReachesThreeGoalsWithoutTouchingTheMovingPerson) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  DaemonStack stack("goals", {});
  const std::string json = (stack.dir() / "summary.json").string();
  ChildProcess run({binary("cosmik-pick-place"), "--json", json, "--timeline", (stack.dir() / "timeline.csv").string()},
                   (stack.dir() / "pick_place.log").string());
  const std::optional<int> rc = run.waitFor(180s);
  ASSERT_TRUE(rc.has_value()) << "pick-and-place did not finish in 180 s\n" << run.log() << stack.logs();
  std::printf("%s", run.log().c_str());
  const nlohmann::json s = nlohmann::json::parse(std::ifstream(json));
  EXPECT_EQ(*rc, 0) << run.log() << stack.logs();
  EXPECT_EQ(s["goals_reached"], 3);
  EXPECT_EQ(s["goals_total"], 3);
  EXPECT_FALSE(s["collided"].get<bool>());
  ASSERT_TRUE(s["min_clearance_cm"].is_number()) << "the observer never saw the person";
  EXPECT_GT(s["min_clearance_cm"].get<double>(), 0.0);
  EXPECT_GT(s["human_frames"].get<int>(), 100);
  // SIGTERM after the run: controlled stop, motors disabled, exit 0.
  EXPECT_EQ(stack.daemon().stop(SIGTERM, 10s), 0) << stack.logs();
  EXPECT_NE(stack.daemon().log().find("stopped: motors disabled"), std::string::npos) << stack.logs();
}

TEST(CosmikdNetns, SilentEstimatorBringsTheArmToRestThenFreshDataResumes) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // The person stands out of the way (bins script) so that only the silence stops the arm.
  DaemonStack stack("stale", withPerson("bins"));
  DaemonObserver obs;
  ASSERT_TRUE(running(obs)) << stack.logs();
  ASSERT_TRUE(sendGoal(obs, poseGoal(11, 0.45, -0.35, 0.25))) << stack.logs();
  ASSERT_TRUE(obs.waitForStatus([](const status_t& s) { return s.mode == kTracking; }, 10s)) << stack.logs();
  std::this_thread::sleep_for(300ms);

  const double t_silence = DaemonObserver::now();
  ASSERT_EQ(stack.human()->stop(SIGKILL, 2s), -SIGKILL);
  // Stop policy: past max_age (250 ms) the status flags the data stale and the arm comes to rest
  // within its deceleration limits, then holds (never a fault).
  EXPECT_TRUE(obs.waitForStatus([](const status_t& s) { return (s.fault_flags & status_t::FAULT_HUMAN_DATA_STALE) != 0; }, 2s));
  std::this_thread::sleep_for(2s);
  const std::vector<StateRecord> after = since(obs.states(), t_silence);
  ASSERT_FALSE(after.empty());
  const auto rest = std::find_if(after.begin(), after.end(), [&](const StateRecord& r) {
    return r.t_s > t_silence + 0.25 && r.mode == kHold && r.speed() < 0.02;
  });
  ASSERT_NE(rest, after.end()) << "the arm did not come to rest and hold after the estimator went silent";
  EXPECT_LT(rest->t_s - t_silence, 1.8) << "rest reached " << rest->t_s - t_silence << " s after the silence";
  for (const StateRecord& r : after) EXPECT_NE(r.mode, kFault);
  const status_t stale = *obs.status();
  EXPECT_EQ(stale.goal_state, +status_t::GOAL_ACTIVE) << "the goal waits for fresh data";
  EXPECT_EQ(stale.mode, kHold);

  // Fresh data again: the goal is resumed and reached.
  stack.startHuman("bins", {});
  EXPECT_TRUE(obs.waitForStatus([](const status_t& s) { return s.goal_id == 11 && s.goal_state == +status_t::GOAL_REACHED; }, 40s))
      << stack.logs();
}

TEST(CosmikdNetns, SigtermDuringMotionStopsTheArmDisablesTheMotorsAndExitsZero) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  DaemonStack stack("sigterm", withPerson("bins"));
  DaemonObserver obs;
  ASSERT_TRUE(running(obs)) << stack.logs();
  ASSERT_TRUE(sendGoal(obs, poseGoal(21, 0.45, -0.35, 0.25))) << stack.logs();
  ASSERT_TRUE(obs.waitForStatus([](const status_t& s) { return s.mode == kTracking; }, 10s)) << stack.logs();
  // Wait for real motion, then terminate mid-way.
  const auto moving_since = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - moving_since < 10s) {
    const auto st = obs.states();
    if (!st.empty() && st.back().speed() > 0.3) break;
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_GT(obs.states().back().speed(), 0.3) << "the arm never moved\n" << stack.logs();
  const double t_term = DaemonObserver::now();
  const int rc = stack.daemon().stop(SIGTERM, 10s);
  const double t_exit = DaemonObserver::now();
  EXPECT_EQ(rc, 0) << stack.logs();
  EXPECT_LT(t_exit - t_term, 4.0);
  // The published states after SIGTERM show the deceleration to rest before the disable.
  const std::vector<StateRecord> after = since(obs.states(), t_term);
  ASSERT_FALSE(after.empty());
  const auto disabled = std::find_if(after.begin(), after.end(), [](const StateRecord& r) { return r.mode == kDisabled; });
  ASSERT_NE(disabled, after.end()) << "no robot_state_t in mode DISABLED before exit\n" << stack.logs();
  EXPECT_LT(disabled->speed(), 0.05) << "disabled while still moving";
  for (auto it = after.begin(); it != disabled; ++it) EXPECT_NE(it->mode, kFault);
  // The simulated motors report themselves disabled (by the daemon, not by their timeout).
  const std::string sim = stack.simarm().log();
  stack.simarm().stop(SIGTERM, 2s);
  const std::string summary = stack.simarm().log();
  EXPECT_NE(summary.find("panda_joint1=disabled"), std::string::npos) << summary;
  EXPECT_EQ(summary.find("comm-loss"), std::string::npos) << "a motor timed out instead of being disabled\n" << summary;
}

/// Encoded bytes of `msg`.
template <class Msg>
std::vector<std::uint8_t> encoded(const Msg& msg) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

TEST(CosmikdNetns, MalformedInputAndATenKilohertzFloodLeaveTheLoopsOnTime) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  DaemonStack stack("flood", withPerson("bins"));
  DaemonObserver obs;
  ASSERT_TRUE(running(obs)) << stack.logs();
  const status_t before = *obs.status();

  // Malformed datagrams on every input channel: random bytes, truncated messages, NaN values,
  // absurd radii, 10,000 capsules, a goal outside the workspace, an unknown command.
  std::mt19937 rng(7);
  std::vector<std::uint8_t> junk(300);
  for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
  for (const char* ch : {"COSMIK_HUMAN_CAPSULES", "COSMIK_HUMAN_KEYPOINTS", "COSMIK_SCENE", "COSMIK_GOAL", "COSMIK_COMMAND"})
    obs.lcm().publish(ch, junk.data(), static_cast<unsigned>(junk.size()));
  human_capsules_t h;
  h.utime = wallUs();
  h.source = "test";
  h.sequence = 1;
  h.frame_id = "world";
  h.n_capsules = 1;
  h.p_a_m = {{0.8, 0.0, 0.3}};
  h.p_b_m = {{std::nan(""), 0.0, 0.3}};
  h.radius_m = {0.05};
  h.body_part = {0};
  h.n_position_std = 0;
  obs.lcm().publish("COSMIK_HUMAN_CAPSULES", &h);
  h.p_b_m = {{1.0, 0.0, 0.3}};
  h.radius_m = {-0.2};
  obs.lcm().publish("COSMIK_HUMAN_CAPSULES", &h);
  const std::vector<std::uint8_t> truncated = encoded(h);
  obs.lcm().publish("COSMIK_HUMAN_CAPSULES", truncated.data(), static_cast<unsigned>(truncated.size() - 5));
  human_capsules_t many = h;
  many.n_capsules = 10'000;
  many.p_a_m.assign(10'000, {0.8, 0.0, 0.3});
  many.p_b_m.assign(10'000, {1.0, 0.0, 0.3});
  many.radius_m.assign(10'000, 0.05);
  many.body_part.assign(10'000, 0);
  obs.lcm().publish("COSMIK_HUMAN_CAPSULES", &many);
  goal_t far = poseGoal(99, 3.0, 0.0, 0.3);
  obs.lcm().publish("COSMIK_GOAL", &far);
  command_t bad;
  bad.utime = wallUs();
  bad.sequence = 1;
  bad.source = "test";
  bad.command = 42;
  obs.lcm().publish("COSMIK_COMMAND", &bad);
  ASSERT_TRUE(obs.waitForStatus(
      [&](const status_t& s) {
        // Four of the five bad capsule messages for sure: the 10,000-capsule one (570 kB in LCM
        // fragments) may already be dropped by the kernel's receive buffer; its wire check is in
        // input_validation_test.
        return s.rejected_human_capsules >= before.rejected_human_capsules + 4 && s.rejected_goals >= before.rejected_goals + 2 &&
               s.rejected_commands >= before.rejected_commands + 2 && s.rejected_scenes >= before.rejected_scenes + 1 &&
               s.rejected_human_keypoints >= before.rejected_human_keypoints + 1;
      },
      3s))
      << "not every malformed message was counted: human capsules " << obs.status()->rejected_human_capsules - before.rejected_human_capsules
      << ", keypoints " << obs.status()->rejected_human_keypoints - before.rejected_human_keypoints << ", goals "
      << obs.status()->rejected_goals - before.rejected_goals << ", commands " << obs.status()->rejected_commands - before.rejected_commands
      << ", scenes " << obs.status()->rejected_scenes - before.rejected_scenes << "; last: " << obs.status()->last_rejection;
  EXPECT_NE(obs.status()->last_rejection.find("COSMIK_"), std::string::npos);

  // Then a goal and, while it is pursued, 3 s of valid human frames at 10 kHz on top of the
  // estimator's own 25 Hz.
  ASSERT_TRUE(sendGoal(obs, poseGoal(31, 0.45, -0.35, 0.25))) << stack.logs();
  const status_t at_flood = *obs.status();
  const double t0 = DaemonObserver::now();
  h.radius_m = {0.05};
  int sent = 0;
  auto next = std::chrono::steady_clock::now();
  while (DaemonObserver::now() - t0 < 3.0) {
    h.utime = wallUs();
    h.sequence = ++sent;
    obs.lcm().publish("COSMIK_HUMAN_CAPSULES", &h);
    next += 100us;
    std::this_thread::sleep_until(next);
  }
  const double t1 = DaemonObserver::now();
  std::this_thread::sleep_for(200ms);
  const status_t after = *obs.status();
  std::printf("flood: %d frames in %.2f s (%.0f Hz)\n", sent, t1 - t0, sent / (t1 - t0));
  EXPECT_GT(sent / (t1 - t0), 5000.0) << "the flood itself was too slow to mean anything";
  // The loops kept their rates: robot_state_t at >= 100 Hz, plans at >= 25 Hz, at most a few
  // missed torque cycles (the documented host stalls of this shared machine), no fault.
  std::size_t states = 0;
  for (const StateRecord& r : obs.states()) states += r.t_s >= t0 && r.t_s <= t1 ? 1 : 0;
  std::size_t plans = 0;
  for (double t : obs.planTimes()) plans += t >= t0 && t <= t1 ? 1 : 0;
  std::printf("during the flood: %zu robot states (%.0f Hz), %zu plans (%.0f Hz), missed cycles %lld -> %lld, "
              "latency p99 %.0f us max %.0f us\n",
              states, states / (t1 - t0), plans, plans / (t1 - t0), static_cast<long long>(at_flood.missed_cycles),
              static_cast<long long>(after.missed_cycles), after.loop_latency_p99_s * 1e6, after.loop_latency_max_s * 1e6);
  EXPECT_GT(states / (t1 - t0), 100.0);
  EXPECT_GT(plans / (t1 - t0), 25.0);
  EXPECT_LE(after.missed_cycles - at_flood.missed_cycles, 30);
  EXPECT_EQ(after.fault_flags & ~(+status_t::FAULT_HUMAN_DATA_STALE | +status_t::FAULT_PLANNER_HEARTBEAT), 0) << after.fault_text;
  EXPECT_NE(after.mode, kFault);
  EXPECT_NE(after.mode, kDisabled);
  // And the goal is still reached.
  EXPECT_TRUE(obs.waitForStatus([](const status_t& s) { return s.goal_id == 31 && s.goal_state == +status_t::GOAL_REACHED; }, 40s))
      << stack.logs();
}

}  // namespace
}  // namespace cosmik::test
