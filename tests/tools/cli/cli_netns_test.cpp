// The real cosmik-cli binary in a private network namespace: `goal pose` and `command stop`
// publish exactly the expected messages; `wait-goal` exits 0 on REACHED, 1 on ABANDONED and on
// timeout while this test publishes status_t.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "lcmtypes/operator_mac.hpp"
#include "lcmtypes/wire_check.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/private_netns.hpp"
#include "tests/support/test_operator_key.hpp"

namespace cosmik::cli {
namespace {

using Clock = std::chrono::steady_clock;
using test::ChildProcess;
using test::kTestLcmUrl;

template <class Msg>
struct Receiver {
  std::vector<Msg> messages;
  int unsigned_messages = 0;  ///< without a valid MAC from the test key
  void onRaw(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    Msg m;
    const auto check = lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m);
    ASSERT_TRUE(check.ok) << check.reason;
    if (!lcmtypes::operatorMacValid(test::testOperatorKey(), channel, static_cast<const std::uint8_t*>(rbuf->data), rbuf->data_size))
      ++unsigned_messages;
    messages.push_back(std::move(m));
  }
};

/// The test operator key, written once per process.
const std::string& keyFile() {
  static const std::string path = test::writeTestOperatorKey(::testing::TempDir());
  return path;
}

/// Starts cosmik-cli on the test URL with the test key; stdout and stderr go to
/// `<TempDir>/<stem>.stdout`, `.stderr`.
ChildProcess startCli(std::vector<std::string> args, const std::string& stem, const std::string& key_file = keyFile()) {
  args.insert(args.begin(), {COSMIK_CLI_BIN, "--lcm-url", kTestLcmUrl, "--key-file", key_file});
  const std::string base = ::testing::TempDir() + stem;
  return ChildProcess(std::move(args), base + ".stdout", base + ".stderr");
}

/// Runs cosmik-cli to completion while handling LCM; returns its exit code (negative: killed).
int runCli(lcm::LCM& lcm, std::vector<std::string> args, const std::string& stem, const std::string& key_file = keyFile()) {
  ChildProcess child = startCli(std::move(args), stem, key_file);
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < deadline) {
    lcm.handleTimeout(20);
    if (const std::optional<int> code = child.waitFor(std::chrono::milliseconds(0))) {
      while (lcm.handleTimeout(100) > 0) {
      }
      return *code;
    }
  }
  return child.stop(SIGKILL, std::chrono::seconds(1));
}

TEST(CliNetns, GoalPoseAndCommandStopPublishExactlyTheExpectedMessages) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  lcm::LCM lcm(kTestLcmUrl);
  ASSERT_TRUE(lcm.good());
  Receiver<goal_t> goals;
  Receiver<command_t> commands;
  lcm.subscribe("COSMIK_GOAL", &Receiver<goal_t>::onRaw, &goals);
  lcm.subscribe("COSMIK_COMMAND", &Receiver<command_t>::onRaw, &commands);

  ASSERT_EQ(runCli(lcm, {"goal", "pose", "0.45", "-0.35", "0.25", "--quat", "0", "1", "0", "0", "--tol-m", "0.015", "--id", "12"},
                   "cli_goal"),
            0);
  ASSERT_EQ(goals.messages.size(), 1U);
  const goal_t& g = goals.messages[0];
  EXPECT_EQ(g.goal_id, 12);
  EXPECT_EQ(g.type, +goal_t::TYPE_EE_POSE);
  EXPECT_EQ(g.frame_id, "world");
  EXPECT_DOUBLE_EQ(g.p_frame_ee_m[0], 0.45);
  EXPECT_DOUBLE_EQ(g.p_frame_ee_m[1], -0.35);
  EXPECT_DOUBLE_EQ(g.p_frame_ee_m[2], 0.25);
  EXPECT_DOUBLE_EQ(g.quat_frame_ee_wxyz[0], 0.0);
  EXPECT_DOUBLE_EQ(g.quat_frame_ee_wxyz[1], 1.0);
  EXPECT_DOUBLE_EQ(g.position_tolerance_m, 0.015);
  EXPECT_DOUBLE_EQ(g.orientation_tolerance_rad, 0.1);
  EXPECT_EQ(g.n_joints, 0);
  EXPECT_EQ(g.auth.client.rfind("cosmik-cli@", 0), 0U) << g.auth.client;

  // Two runs of the client: each command signed, the counter rising across runs.
  for (int i = 1; i <= 2; ++i) ASSERT_EQ(runCli(lcm, {"command", "stop"}, "cli_command"), 0);
  ASSERT_EQ(commands.messages.size(), 2U);
  for (int i = 0; i < 2; ++i) {
    const command_t& c = commands.messages[static_cast<std::size_t>(i)];
    EXPECT_EQ(c.command, +command_t::COMMAND_STOP);
    EXPECT_EQ(c.auth.client.rfind("cosmik-cli@", 0), 0U) << c.auth.client;
    EXPECT_GT(c.utime, 0);
  }
  EXPECT_GT(commands.messages[1].auth.counter, commands.messages[0].auth.counter);
  EXPECT_EQ(goals.unsigned_messages + commands.unsigned_messages, 0) << "every message carries the test key's MAC";
  EXPECT_TRUE(goals.messages.size() == 1U) << "nothing else on COSMIK_GOAL";

  // Without a readable key nothing goes out, and the error names the file.
  ASSERT_EQ(runCli(lcm, {"command", "stop"}, "cli_nokey", "/nonexistent/operator.key"), 1);
  EXPECT_EQ(commands.messages.size(), 2U);
}

status_t status(std::int64_t goal_id, std::int8_t goal_state, std::int64_t sequence) {
  status_t s{};
  s.sequence = sequence;
  s.goal_id = goal_id;
  s.goal_state = goal_state;
  s.goal_position_error_m = 0.01;
  s.fault_joint = -1;
  s.phase = status_t::PHASE_RUNNING;
  s.fault_text = goal_state == status_t::GOAL_ABANDONED ? "stopped by command" : "";
  return s;
}

/// How a `wait-goal` run ended.
struct WaitGoalRun {
  int exit_code;  ///< negative: killed
  std::string stderr_text;
};

/// Starts `wait-goal 5` and publishes status_t at 10 Hz: goal 4 REACHED, goal 5 ACTIVE, then goal 5
/// in final_state, until wait-goal ends.
WaitGoalRun waitGoalWhilePublishing(lcm::LCM& lcm, std::int8_t final_state, const std::string& timeout_s,
                                    const std::string& stem) {
  ChildProcess child = startCli({"wait-goal", "5", "--timeout-s", timeout_s}, stem);
  for (int i = 0; i < 300; ++i) {
    // Another goal's REACHED must not end the wait; goal 5 is ACTIVE for 0.5 s, then final_state.
    const status_t s = i < 2 ? status(4, status_t::GOAL_REACHED, i) : status(5, i < 5 ? +status_t::GOAL_ACTIVE : final_state, i);
    EXPECT_EQ(lcm.publish("COSMIK_STATUS", &s), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (const std::optional<int> code = child.waitFor(std::chrono::milliseconds(0))) {
      EXPECT_GE(i, 5) << "wait-goal ended before goal 5 had a final state: " << child.stderrLog();
      return {*code, child.stderrLog()};
    }
  }
  return {child.stop(SIGKILL, std::chrono::seconds(1)), child.stderrLog()};
}

TEST(CliNetns, WaitGoalExitsZeroOnReachedAndOneOnAbandonedOrTimeout) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  lcm::LCM lcm(kTestLcmUrl);
  ASSERT_TRUE(lcm.good());
  EXPECT_EQ(waitGoalWhilePublishing(lcm, status_t::GOAL_REACHED, "20", "cli_wait_reached").exit_code, 0);
  const WaitGoalRun abandoned = waitGoalWhilePublishing(lcm, status_t::GOAL_ABANDONED, "20", "cli_wait_abandoned");
  EXPECT_EQ(abandoned.exit_code, 1);
  EXPECT_NE(abandoned.stderr_text.find("goal 5 abandoned: stopped by command"), std::string::npos) << abandoned.stderr_text;
  // Goal 5 stays ACTIVE: the 1.5 s timeout ends it.
  const auto t0 = Clock::now();
  const WaitGoalRun timed_out = waitGoalWhilePublishing(lcm, status_t::GOAL_ACTIVE, "1.5", "cli_wait_timeout");
  EXPECT_EQ(timed_out.exit_code, 1);
  EXPECT_LT(Clock::now() - t0, std::chrono::seconds(5));
  EXPECT_NE(timed_out.stderr_text.find("timeout: goal 5 not reached; still ACTIVE"), std::string::npos)
      << timed_out.stderr_text;
}

TEST(CliNetns, StatusOncePrintsTheBlock) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  lcm::LCM lcm(kTestLcmUrl);
  ASSERT_TRUE(lcm.good());
  ChildProcess child = startCli({"status", "--once"}, "cli_status_once");
  std::optional<int> code;
  for (int i = 0; i < 50 && !code; ++i) {
    const status_t s = status(9, status_t::GOAL_ACTIVE, i);
    EXPECT_EQ(lcm.publish("COSMIK_STATUS", &s), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    code = child.waitFor(std::chrono::milliseconds(0));
  }
  EXPECT_EQ(code.value_or(-1), 0) << "status --once must exit 0 within 5 s of status_t at 10 Hz";
  const std::string out = child.log();
  EXPECT_NE(out.find("phase RUNNING"), std::string::npos) << out;
  EXPECT_NE(out.find("goal     9 ACTIVE"), std::string::npos) << out;
}

}  // namespace
}  // namespace cosmik::cli
