// cosmikd end to end: the daemon, the simulated arm (cosmik-simarm on the loopback CAN bus) and a
// simulated person (cosmik-human) as separate processes, talking LCM inside a private network
// namespace: goals reached around a moving person without contact, then a controlled stop on
// SIGTERM; malformed datagrams on every input channel counted. The reactions to faults, one
// test per fault, are cosmikd_fault_matrix_test.cpp.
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

StackOptions withPerson(const std::string& script) {
  StackOptions o;
  o.human_script = script;
  return o;
}

TEST(CosmikdNetns, ReachesThreeGoalsWithoutTouchingTheMovingPerson) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // A second attempt only after a fault the host's stall explains (hostStallBehindTheFault).
  for (int attempt = 1;; ++attempt) {
    waitForAQuietHost(HostStall::kQuietShare, 30s);
    const double t_start = DaemonObserver::now();
    DaemonStack stack("goals", {});
    DaemonObserver obs;
    const std::string json = (stack.dir() / "summary.json").string();
    ChildProcess run({binary("cosmik-pick-place"), "--key-file", stack.keyFile(), "--json", json, "--timeline",
                      (stack.dir() / "timeline.csv").string()},
                     (stack.dir() / "pick_place.log").string());
    const std::optional<int> rc = run.waitFor(180s);
    ASSERT_TRUE(rc.has_value()) << "pick-and-place did not finish in 180 s\n" << run.log() << stack.logs();
    std::printf("%s", run.log().c_str());
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(json));
    const bool spoilt = s.value("goals_reached", 0) != 3 || s.value("collided_while_moving", false);
    if (const HostStall h = hostStallBehindTheFault(stack, obs, 20, t_start); h.faulted || (h.starved && spoilt)) {
      std::printf("attempt %d: %s: %s\n", attempt, h.text.c_str(), h.stalled ? "a host stall" : "no host stall explains it");
      if (h.stalled && attempt < 2) continue;
    }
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
    return;
  }
}

// OpenArm on its Damiao motors (daemon/cosmikd_openarm_sim.yaml), its cell's three goals
// (tools/pick_place/cells/openarm.yaml) with the person moved to them: what
// `tools/demo --robot openarm` runs, once, judged as the demo judges it.
TEST(CosmikdNetns, OpenArmReachesItsCellsGoalsWithoutTouchingThePerson) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  const std::string source(COSMIK_SOURCE_DIR);
  StackOptions o;
  o.robot = "openarm";
  o.human_args = {"--shift-m=-0.16,0.0,-0.18"};  // the cell's person_shift_m
  // A second attempt only after a fault or a missed reply the host's stall explains.
  for (int attempt = 1;; ++attempt) {
    waitForAQuietHost(HostStall::kQuietShare, 30s);
    const double t_start = DaemonObserver::now();
    DaemonStack stack("openarm", o);
    DaemonObserver obs;
    const std::string json = (stack.dir() / "summary.json").string();
    ChildProcess run({binary("cosmik-pick-place"), "--robot", source + "/planner/robots/openarm/openarm.yaml", "--cell",
                      source + "/tools/pick_place/cells/openarm.yaml", "--key-file", stack.keyFile(), "--json", json},
                     (stack.dir() / "pick_place.log").string());
    const std::optional<int> rc = run.waitFor(180s);
    ASSERT_TRUE(rc.has_value()) << "pick-and-place did not finish in 180 s\n" << run.log() << stack.logs();
    std::printf("%s", run.log().c_str());
    const nlohmann::json s = nlohmann::json::parse(std::ifstream(json));
    const bool spoilt = s.value("goals_reached", 0) != 3 || s.value("missed_can_replies", 0) != 0;
    if (const HostStall h = hostStallBehindTheFault(stack, obs, 20, t_start); h.faulted || (h.starved && spoilt)) {
      std::printf("attempt %d: %s: %s\n", attempt, h.text.c_str(), h.stalled ? "a host stall" : "no host stall explains it");
      if (h.stalled && attempt < 2) continue;
    }
    EXPECT_EQ(*rc, 0) << run.log() << stack.logs();
    EXPECT_EQ(s["goals_reached"], 3);
    EXPECT_FALSE(s["collided"].get<bool>());
    EXPECT_EQ(s["missed_can_replies"], 0);
    ASSERT_TRUE(s["min_clearance_cm"].is_number()) << "the observer never saw the person";
    EXPECT_EQ(stack.daemon().stop(SIGTERM, 10s), 0) << stack.logs();
    return;
  }
}

TEST(CosmikdNetns, MalformedInputOnEveryChannelIsCountedAndAGoalIsStillReached) {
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
  h.source = "cosmik-human";  // a named source: refused for its values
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
  static_cast<void>(obs.publishSigned("COSMIK_GOAL", poseGoal(99, 3.0, 0.0, 0.3)));
  command_t bad;
  bad.utime = wallUs();
  bad.command = 42;
  static_cast<void>(obs.publishSigned("COSMIK_COMMAND", bad));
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

  // Then a goal: it is still reached.
  ASSERT_TRUE(sendGoal(obs, poseGoal(31, 0.45, -0.35, 0.25))) << stack.logs();
  const status_t after = *obs.status();
  EXPECT_EQ(after.fault_flags & ~(+status_t::FAULT_HUMAN_DATA_STALE | +status_t::FAULT_PLANNER_HEARTBEAT), 0) << after.fault_text;
  // And the goal is still reached.
  EXPECT_TRUE(obs.waitForStatus([](const status_t& s) { return s.goal_id == 31 && s.goal_state == +status_t::GOAL_REACHED; }, 40s))
      << stack.logs();
}

}  // namespace
}  // namespace cosmik::test
