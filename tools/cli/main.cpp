// cosmik-cli: operator commands to cosmikd over LCM (goals, mode commands) and its status.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>

#include "lcmtypes/operator_mac.hpp"
#include "lcmtypes/wire_check.hpp"
#include "tools/cli/check_robot.hpp"
#include "tools/cli/cli_messages.hpp"
#include "tools/cli/goal_waiter.hpp"
#include "tools/cli/status_view.hpp"
#include "tools/common/stop_signal.hpp"
#include "tools/common/wall_clock.hpp"

namespace {

using namespace cosmik;
using Clock = std::chrono::steady_clock;

constexpr const char* kGoalChannel = "COSMIK_GOAL";
constexpr const char* kCommandChannel = "COSMIK_COMMAND";
constexpr const char* kStatusChannel = "COSMIK_STATUS";
constexpr const char* kRobotStateChannel = "COSMIK_ROBOT_STATE";
constexpr const char* kPlanChannel = "COSMIK_PLAN";

/// Received messages, decoded only after the wire check; rejected datagrams are counted.
struct Inbox {
  cli::StatusView view;
  std::optional<cli::GoalWaiter> waiter;
  int statuses = 0;
  int rejected = 0;

  template <class Msg>
  bool decode(const lcm::ReceiveBuffer* rbuf, Msg& msg) {
    const bool ok = lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), msg).ok;
    rejected += ok ? 0 : 1;
    return ok;
  }
  void onStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    status_t s;
    if (!decode(rbuf, s)) return;
    ++statuses;
    view.onStatus(s);
    if (waiter) waiter->onStatus(s);
  }
  void onRobotState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    robot_state_t s;
    if (decode(rbuf, s)) view.onRobotState(s);
  }
  void onPlan(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    plan_t p;
    if (decode(rbuf, p)) view.onPlan(p);
  }
};

lcm::LCM openLcm(const std::string& url) {
  lcm::LCM lcm(url);
  if (!lcm.good()) throw std::runtime_error("LCM could not open " + url);
  return lcm;
}

/// Signs `msg` and publishes it on `channel`.
template <class Msg>
void publishSigned(const std::string& url, const std::string& key_file, Msg& msg, const char* channel) {
  lcmtypes::OperatorSigner signer(lcmtypes::loadOperatorKey(key_file, /*require_private=*/false), cli::clientName());
  const std::vector<std::uint8_t> bytes = signer.sign(msg, channel);
  lcm::LCM lcm = openLcm(url);
  if (lcm.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size())) != 0)
    throw std::runtime_error(std::string("publishing on ") + channel + " failed");
}

int publishGoal(const std::string& url, const std::string& key_file, goal_t goal) {
  publishSigned(url, key_file, goal, kGoalChannel);
  std::printf("published goal_t id %lld (%s) on %s as %s\n", static_cast<long long>(goal.goal_id),
              goal.type == goal_t::TYPE_EE_POSE ? "pose" : "joints", kGoalChannel, goal.auth.client.c_str());
  return 0;
}

int publishCommand(const std::string& url, const std::string& key_file, const std::string& name) {
  const std::optional<std::int8_t> command = cli::commandFromName(name);
  if (!command) throw std::invalid_argument("command: unknown '" + name + "'");
  command_t msg = cli::makeCommand(*command, tools::wallClockUs());
  publishSigned(url, key_file, msg, kCommandChannel);
  std::printf("published command_t %s as %s (counter %lld) on %s\n", name.c_str(), msg.auth.client.c_str(),
              static_cast<long long>(msg.auth.counter), kCommandChannel);
  return 0;
}

int showStatus(const std::string& url, bool follow, bool once, double timeout_s) {
  lcm::LCM lcm = openLcm(url);
  Inbox inbox;
  lcm.subscribe(kStatusChannel, &Inbox::onStatus, &inbox);
  lcm.subscribe(kRobotStateChannel, &Inbox::onRobotState, &inbox);
  lcm.subscribe(kPlanChannel, &Inbox::onPlan, &inbox);
  tools::installStopSignalHandlers();
  const bool tty = isatty(STDOUT_FILENO) == 1;
  const auto start = Clock::now();
  auto next_draw = start + std::chrono::seconds(1);
  while (!tools::stopRequested()) {
    lcm.handleTimeout(100);
    if (once && inbox.view.hasStatus()) {
      std::fputs(inbox.view.block().c_str(), stdout);
      return 0;
    }
    if (once && Clock::now() - start > std::chrono::duration<double>(timeout_s)) {
      std::fprintf(stderr, "cosmik-cli: no status_t on %s within %.1f s\n", kStatusChannel, timeout_s);
      return 1;
    }
    if (once || Clock::now() < next_draw) continue;
    next_draw += std::chrono::seconds(1);
    if (follow) {
      std::printf("%s\n", inbox.view.line().c_str());
    } else {
      // In a terminal the block is redrawn in place; into a pipe it is appended.
      std::printf("%s%s%s", tty ? "\033[H\033[2J" : "", inbox.view.block().c_str(), tty ? "" : "\n");
    }
    std::fflush(stdout);
  }
  return 0;
}

int waitGoal(const std::string& url, std::int64_t goal_id, double timeout_s) {
  lcm::LCM lcm = openLcm(url);
  Inbox inbox;
  inbox.waiter.emplace(goal_id);
  lcm.subscribe(kStatusChannel, &Inbox::onStatus, &inbox);
  tools::installStopSignalHandlers();
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (!tools::stopRequested() && inbox.waiter->outcome() == cli::GoalOutcome::kPending && Clock::now() < deadline)
    lcm.handleTimeout(100);
  const cli::GoalOutcome outcome = inbox.waiter->outcome();
  if (outcome == cli::GoalOutcome::kReached) {
    std::printf("%s\n", inbox.waiter->explanation().c_str());
    return 0;
  }
  const char* why = outcome == cli::GoalOutcome::kAbandoned ? "" : tools::stopRequested() ? "interrupted: " : "timeout: ";
  std::fprintf(stderr, "cosmik-cli: %s%s\n", why, inbox.waiter->explanation().c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Operator commands to cosmikd over LCM: goals, mode commands, status"};
  app.require_subcommand(1);
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  app.add_option("--lcm-url", url, "LCM provider URL");
  std::string key_file = "/etc/cosmik/operator.key";
  app.add_option("--key-file", key_file, "operator key that signs goals and commands (readable by group cosmik)")
      ->capture_default_str();

  CLI::App* goal = app.add_subcommand("goal", "publish a goal_t on COSMIK_GOAL (frame world)");
  goal->require_subcommand(1);
  CLI::App* pose = goal->add_subcommand("pose", "TCP pose goal");
  cli::PoseGoalArgs pose_args;
  std::vector<double> xyz, quat;
  std::int64_t goal_id = -1;
  pose->add_option("xyz", xyz, "TCP position X Y Z in world [m]")->expected(3)->required();
  pose->add_option("--quat", quat, "TCP orientation W X Y Z (default 0 1 0 0: tool pointing down)")->expected(4);
  pose->add_option("--tol-m", pose_args.position_tolerance_m, "position tolerance [m]");
  pose->add_option("--tol-rad", pose_args.orientation_tolerance_rad, "orientation tolerance [rad]");
  pose->add_option("--id", goal_id, "goal id (default: wall clock in ms)");
  CLI::App* joints = goal->add_subcommand("joints", "joint-space goal");
  cli::JointGoalArgs joint_args;
  joints->add_option("q", joint_args.q_rad, "joint targets Q1..Qn [rad]")->required();
  joints->add_option("--tol-rad", joint_args.joint_tolerance_rad, "per-joint tolerance [rad]");
  joints->add_option("--id", goal_id, "goal id (default: wall clock in ms)");

  CLI::App* command = app.add_subcommand("command", "publish a command_t on COSMIK_COMMAND");
  std::string command_name;
  command->add_option("name", command_name, "enable | disable | hold | stop | resume")
      ->required()
      ->check(CLI::IsMember({"enable", "disable", "hold", "stop", "resume"}));

  CLI::App* status = app.add_subcommand("status", "show status_t (+ robot_state_t, plan_t) once a second");
  bool follow = false, once = false;
  double status_timeout_s = 5.0;
  status->add_flag("--follow", follow, "one line per second instead of a refreshed block");
  status->add_flag("--once", once, "print the first status received and exit (1 if none)");
  status->add_option("--timeout-s", status_timeout_s, "--once: how long to wait [s]")->check(CLI::PositiveNumber);

  CLI::App* wait = app.add_subcommand("wait-goal", "exit 0 when goal ID is REACHED, 1 on ABANDONED or timeout");
  std::int64_t wait_id = 0;
  double wait_timeout_s = 60.0;
  wait->add_option("id", wait_id, "goal id")->required();
  wait->add_option("--timeout-s", wait_timeout_s, "give up after [s]")->check(CLI::PositiveNumber);

  CLI::App* check = app.add_subcommand(
      "check-robot", "check a robot description before powering the arm: capsule coverage, self-pairs, motor ranges");
  cli::CheckRobotArgs check_args;
  check->add_option("robot", check_args.robot, "robot YAML, or a shipped robot's name")->required();
  check->add_option("--arm", check_args.arm_yaml, "arm driver config (its `arm:` map): joint limits and gains vs the motors");
  check->add_option("--tolerance-mm", check_args.coverage_tolerance_m, "coverage: how far outside its capsules a hull point may lie [mm]")
      ->transform([](const std::string& mm) { return std::to_string(std::stod(mm) * 1e-3); })
      ->check(CLI::NonNegativeNumber);
  check->add_flag("--pd-on-motors", check_args.pd_on_motors,
                  "the PD runs on the motors (torque_loop.pd_location: motor): gains must fit the MIT kp/kd fields");

  CLI11_PARSE(app, argc, argv);
  if (check->parsed()) return cli::checkRobot(check_args, stdout, stderr);
  try {
    const std::int64_t id = goal_id >= 0 ? goal_id : tools::wallClockUs() / 1000;
    if (pose->parsed()) {
      for (std::size_t i = 0; i < 3; ++i) pose_args.p_world_ee_m[i] = xyz[i];
      if (quat.size() == 4)
        for (std::size_t i = 0; i < 4; ++i) pose_args.quat_world_ee_wxyz[i] = quat[i];
      pose_args.goal_id = id;
      return publishGoal(url, key_file, cli::makePoseGoal(pose_args, tools::wallClockUs()));
    }
    if (joints->parsed()) {
      joint_args.goal_id = id;
      return publishGoal(url, key_file, cli::makeJointGoal(joint_args, tools::wallClockUs()));
    }
    if (command->parsed()) return publishCommand(url, key_file, command_name);
    if (status->parsed()) return showStatus(url, follow, once, status_timeout_s);
    if (wait->parsed()) return waitGoal(url, wait_id, wait_timeout_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-cli: %s\n", e.what());
    return 1;
  }
  return 1;
}
