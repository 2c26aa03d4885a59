// The trust boundary, tried as a host on the robot's LAN would: two network namespaces joined by
// a veth pair. This process's private namespace is the robot PC, with its default (and so
// multicast) route on the veth and none on loopback, so LCM joins the group on the LAN
// interface as on a real robot PC; cosmik-simarm, cosmikd and cosmik-human run there. The other
// namespace is a host on the LAN (192.0.2.2) with the multicast route, sending with ttl=1.
// With the shipped defaults every attempt from the LAN (a goal, ENABLE, RESUME, DISABLE, a scene,
// empty and future-stamped human frames, a replayed command, even signed with the right key) is
// refused and counted with its reason, the arm never moves and the planner keeps its person; a
// replay, a future stamp or an unnamed estimator is refused on the robot PC itself too. With the
// LAN host named as a peer, the signed ones work, the unsigned and replayed ones still do not,
// and DISABLE on an arm without brakes stops and holds.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sched.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/scene_t.hpp"
#include "tests/integration/cosmikd_stack.hpp"
#include "tests/support/lcm_datagrams.hpp"
#include "tests/support/private_netns.hpp"
#include "tests/support/test_operator_key.hpp"

namespace cosmik::test {
namespace {

using namespace std::chrono_literals;

constexpr const char* kLanAddress = "192.0.2.2";
constexpr const char* kLanLcmUrl = "udpm://239.255.76.67:7667?ttl=1";

bool sh(const std::string& cmd) {
  const int rc = std::system((cmd + " >/dev/null 2>&1").c_str());
  return rc == 0;
}

/// The robot PC (this namespace) and a LAN host (a named namespace) on one veth pair.
class RobotLan {
 public:
  RobotLan() : name_("cosmik-lan-" + std::to_string(::getpid())) {
    const std::string in_lan = "ip netns exec " + name_ + " ";
    const std::vector<std::string> steps = {
        "ip route del 224.0.0.0/4 dev lo",  // the private namespace's loopback route: a robot PC has none
        "ip netns add " + name_,
        "ip link add cosmik-robot0 type veth peer name cosmik-lan0 netns " + name_,
        "ip addr add 192.0.2.1/24 dev cosmik-robot0",
        "ip link set cosmik-robot0 up",
        "ip route add default via 192.0.2.2",
        in_lan + "ip link set lo up",
        in_lan + "ip addr add 192.0.2.2/24 dev cosmik-lan0",
        in_lan + "ip link set cosmik-lan0 up",
        in_lan + "ip route add default via 192.0.2.1",
    };
    for (const std::string& s : steps)
      if (!sh(s)) {
        error_ = "network set-up failed: " + s;
        return;
      }
  }
  ~RobotLan() { sh("ip netns del " + name_); }
  RobotLan(const RobotLan&) = delete;
  RobotLan& operator=(const RobotLan&) = delete;

  [[nodiscard]] const std::string& error() const { return error_; }
  /// argv run on the LAN host.
  [[nodiscard]] std::vector<std::string> onLan(std::vector<std::string> argv) const {
    argv.insert(argv.begin(), {"/usr/sbin/ip", "netns", "exec", name_});
    return argv;
  }
  /// A UDP socket of the LAN host (ttl 1): made by a thread that enters its namespace, so the
  /// socket belongs to it while this process stays on the robot PC.
  [[nodiscard]] int lanSocket() const {
    int fd = -1;
    std::thread([&] {
      const int ns = open(("/run/netns/" + name_).c_str(), O_RDONLY | O_CLOEXEC);
      if (ns >= 0 && setns(ns, CLONE_NEWNET) == 0) fd = udpSender(1);
      if (ns >= 0) close(ns);
    }).join();
    return fd;
  }

 private:
  std::string name_;
  std::string error_;
};

/// Runs argv to its end (20 s at most); its exit code.
int run(const std::vector<std::string>& argv, const std::string& log) {
  ChildProcess p(argv, log);
  const std::optional<int> rc = p.waitFor(20s);
  return rc ? *rc : p.stop(SIGKILL, 1s);
}

std::vector<std::string> cli(const DaemonStack& stack, std::vector<std::string> args) {
  args.insert(args.begin(), {binary("cosmik-cli"), "--lcm-url", kLanLcmUrl, "--key-file", stack.keyFile()});
  return args;
}

human_capsules_t humanFrame(const std::string& source, std::int64_t utime_us, int capsules) {
  human_capsules_t h;
  h.utime = utime_us;
  h.source = source;
  h.sequence = utime_us / 1000;
  h.frame_id = "world";
  h.n_capsules = capsules;
  for (int i = 0; i < capsules; ++i) {
    h.p_a_m.push_back({1.0, 0.5, 0.3});
    h.p_b_m.push_back({1.0, 0.7, 0.3});
    h.radius_m.push_back(0.05);
    h.body_part.push_back(0);
  }
  h.n_position_std = 0;
  return h;
}

scene_t emptyScene() {
  scene_t s;
  s.utime = wallUs();
  s.sequence = 1;
  s.frame_id = "world";
  s.n_capsules = s.n_spheres = s.n_boxes = 0;
  return s;
}

/// Attempts and their refusals: each must raise a status_t counter, with a last_rejection that
/// names the channel and the reason.
struct Attempts {
  DaemonObserver& obs;
  int fd;
  /// Sends `encoded` from the LAN socket on `channel`; the refusal's reason must hold `reason`.
  template <class Count>
  void refusedFromLan(const char* what, const std::string& channel, const std::vector<std::uint8_t>& encoded, Count count,
                      const std::string& reason = std::string("from ") + kLanAddress) {
    const status_t before = *obs.status();
    ASSERT_TRUE(sendTo(fd, kLcmGroup, kLcmPort, shortDatagram(channel, encoded)));
    expectCounted(what, before, count, reason, channel);
  }
  /// `channel` "": the refused datagram names none.
  template <class Count>
  void expectCounted(const char* what, const status_t& before, Count count, const std::string& reason, const std::string& channel) {
    const bool counted = obs.waitForStatus(
        [&](const status_t& s) {
          return count(s) > count(before) && s.last_rejection.find(channel.empty() ? "a datagram" : channel) == 0;
        },
        3s);
    const status_t s = *obs.status();
    EXPECT_TRUE(counted) << what << ": not counted; last rejection '" << s.last_rejection << "'";
    EXPECT_NE(s.last_rejection.find(reason), std::string::npos) << what << ": " << s.last_rejection;
    std::printf("  %-34s refused: %s\n", what, s.last_rejection.c_str());
  }
};

std::int64_t foreign(const status_t& s) { return s.rejected_foreign; }

template <class Msg>
std::vector<std::uint8_t> signedBytes(Msg msg, const std::string& channel, const std::string& client) {
  lcmtypes::OperatorSigner signer(testOperatorKey(), client);
  return signer.sign(msg, channel);
}

double fastestJoint(const std::vector<StateRecord>& states) {
  double v = 0.0;
  for (const StateRecord& r : states) v = std::max(v, r.maxJointSpeed());
  return v;
}

/// The last half second of states all slower than 0.01 rad/s on every joint.
bool atRest(const DaemonObserver& obs) {
  const std::vector<StateRecord> recent = since(obs.states(), DaemonObserver::now() - 0.5);
  return recent.size() >= 50 && fastestJoint(recent) < 0.01;
}

TEST(CosmikdTrustBoundary, NothingFromTheLanMovesStopsOrBlindsTheArm) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  RobotLan lan;
  ASSERT_EQ(lan.error(), "");
  DaemonStack stack("trust_default", {});
  DaemonObserver obs;
  ASSERT_TRUE(running(obs)) << stack.logs();
  ASSERT_TRUE(obs.waitForStatus([](const status_t& s) { return s.human_source == "cosmik-human" && s.human_capsules_age_s >= 0; }, 10s))
      << "the estimator on the robot PC is followed\n" << stack.logs();
  // From rest: the simulated arm settles onto its hold after the enable.
  ASSERT_TRUE(obs.waitForStatus([&](const status_t&) { return atRest(obs); }, 10s)) << "the arm never came to rest\n" << stack.logs();
  const double t0 = DaemonObserver::now();
  const status_t start = *obs.status();
  const int fd = lan.lanSocket();
  ASSERT_GE(fd, 0);
  Attempts a{obs, fd};

  std::printf("from the LAN host %s:\n", kLanAddress);
  // cosmik-cli from the LAN, with the right key even: the origin alone refuses it.
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"goal", "pose", "0.45", "-0.35", "0.25", "--quat", "0", "1", "0", "0", "--id", "4242"},
           {"command", "enable"},
           {"command", "resume"},
           {"command", "disable"}}) {
    const status_t before = *obs.status();
    ASSERT_EQ(run(lan.onLan(cli(stack, args)), (stack.dir() / "lan_cli.log").string()), 0);
    a.expectCounted(("cosmik-cli " + args[0] + " " + args[1]).c_str(), before, foreign, std::string("from ") + kLanAddress,
                    args[0] == "goal" ? "COSMIK_GOAL" : "COSMIK_COMMAND");
  }
  a.refusedFromLan("a signed scene", "COSMIK_SCENE", signedBytes(emptyScene(), "COSMIK_SCENE", "lan"),
                   [](const status_t& s) { return s.rejected_scenes; });
  a.refusedFromLan("an empty human frame", "COSMIK_HUMAN_CAPSULES", encoded(humanFrame("cosmik-human", wallUs(), 0)),
                   [](const status_t& s) { return s.rejected_human_capsules; });
  a.refusedFromLan("a human frame 90 ms ahead", "COSMIK_HUMAN_CAPSULES", encoded(humanFrame("cosmik-human", wallUs() + 90'000, 0)),
                   [](const status_t& s) { return s.rejected_human_capsules; });
  // A command recorded on the robot PC (accepted there once), replayed from the LAN and locally.
  const status_t before_hold = *obs.status();
  command_t hold_command;
  hold_command.utime = wallUs();
  hold_command.command = command_t::COMMAND_HOLD;
  const std::vector<std::uint8_t> hold = obs.publishSigned("COSMIK_COMMAND", hold_command);
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(obs.status()->rejected_commands, before_hold.rejected_commands) << "the robot PC's own HOLD is taken";
  a.refusedFromLan("a replayed HOLD", "COSMIK_COMMAND", hold, [](const status_t& s) { return s.rejected_commands; });

  std::printf("on the robot PC itself:\n");
  const auto local = [&](const char* what, const std::string& channel, const std::vector<std::uint8_t>& bytes, auto count,
                         const std::string& reason) {
    const status_t before = *obs.status();
    obs.lcm().publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
    a.expectCounted(what, before, count, reason, channel);
  };
  const auto commands = [](const status_t& s) { return s.rejected_commands; };
  const auto humans = [](const status_t& s) { return s.rejected_human_capsules; };
  local("the HOLD again", "COSMIK_COMMAND", hold, commands, "a replay");
  command_t forged;
  forged.utime = wallUs();
  forged.command = command_t::COMMAND_RESUME;
  forged.auth.client = "test";
  forged.auth.counter = wallUs();
  local("an unsigned RESUME", "COSMIK_COMMAND", encoded(forged), commands, "not signed with the operator key");
  local("a frame of an unnamed estimator", "COSMIK_HUMAN_CAPSULES", encoded(humanFrame("intruder", wallUs(), 0)), humans,
        "not in human.sources");
  local("a human frame 90 ms ahead", "COSMIK_HUMAN_CAPSULES", encoded(humanFrame("cosmik-human", wallUs() + 90'000, 0)), humans,
        "ms in the future");
  // A malformed fragment (LCM 1.3.1 writes out of bounds on it, lcm_input_filter_test.cpp): refused, the daemon runs on.
  const int local_fd = udpSender(0);
  const status_t before_fragment = *obs.status();
  for (const auto& d : wrappingFragments("COSMIK_GOAL")) ASSERT_TRUE(sendTo(local_fd, kLcmGroup, kLcmPort, d));
  close(local_fd);
  a.expectCounted("a wrapping LCM fragment", before_fragment, foreign, "a fragment of a large LCM message", "");
  EXPECT_EQ(obs.status()->rejected_goals, before_fragment.rejected_goals + 1) << "the first fragment names COSMIK_GOAL";

  std::this_thread::sleep_for(1s);
  const status_t end = *obs.status();
  EXPECT_TRUE(stack.daemon().running()) << stack.logs();
  EXPECT_GE(end.rejected_foreign - start.rejected_foreign, 9) << "every LAN datagram and both fragments counted";
  EXPECT_EQ(end.goal_id, start.goal_id) << "no goal taken";
  EXPECT_EQ(end.mode, +robot_state_t::MODE_HOLD) << "enabled and holding: neither DISABLE nor anything else came through";
  EXPECT_EQ(end.human_source, "cosmik-human");
  EXPECT_EQ(end.fault_flags & +status_t::FAULT_HUMAN_DATA_STALE, 0) << "the planner kept its person";
  EXPECT_GT(end.human_capsules_age_s, 0.0);
  EXPECT_LT(end.human_capsules_age_s, 0.25);
  const double v = fastestJoint(since(obs.states(), t0));
  EXPECT_LT(v, 0.02) << "the arm moved: " << v << " rad/s";
  std::printf("arm: fastest joint %.4f rad/s throughout; %lld datagrams from elsewhere refused\n", v,
              static_cast<long long>(end.rejected_foreign - start.rejected_foreign));
  close(fd);
}

TEST(CosmikdTrustBoundary, ANamedPeerMayCommandWithTheKeyButNotWithoutIt) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  RobotLan lan;
  ASSERT_EQ(lan.error(), "");
  StackOptions o;
  // An arm without brakes keeps no last pose (it falls away from it once disabled).
  o.config_edits = {{"  brakes: true ", "  brakes: false "},
                    {"    last_pose_file: last_pose.yaml", "    last_pose_file: \"\""},
                    {"  sources: [cosmik-human]", "  sources: [cosmik-human, lan-estimator]"},
                    {"human:\n", "lcm:\n  accept_from: {peers: [192.0.2.2]}\nhuman:\n"}};
  DaemonStack stack("trust_peer", o);
  DaemonObserver obs;
  ASSERT_TRUE(running(obs)) << stack.logs();
  const int fd = lan.lanSocket();
  ASSERT_GE(fd, 0);
  Attempts a{obs, fd};
  const auto goals = [](const status_t& s) { return s.rejected_goals; };
  const auto commands = [](const status_t& s) { return s.rejected_commands; };
  const auto humans = [](const status_t& s) { return s.rejected_human_capsules; };

  // Unsigned from the peer: refused by the operator gate.
  goal_t unsigned_goal = poseGoal(7, 0.45, -0.35, 0.25);
  unsigned_goal.auth.client = "lan";
  unsigned_goal.auth.counter = wallUs();
  a.refusedFromLan("an unsigned goal", "COSMIK_GOAL", encoded(unsigned_goal), goals, "auth.mac: not signed with the operator key");

  // Signed, with cosmik-cli on the LAN host: taken, and reached.
  const double t_goal = DaemonObserver::now();
  ASSERT_EQ(run(lan.onLan(cli(stack, {"goal", "pose", "0.45", "-0.35", "0.25", "--quat", "0", "1", "0", "0", "--id", "4242"})),
                (stack.dir() / "lan_cli.log").string()),
            0);
  ASSERT_TRUE(obs.waitForStatus([](const status_t& s) { return s.goal_id == 4242; }, 5s)) << "the peer's goal was not taken\n" << stack.logs();
  EXPECT_TRUE(obs.waitForStatus([](const status_t& s) { return s.goal_id == 4242 && s.goal_state == +status_t::GOAL_REACHED; }, 60s))
      << stack.logs();
  EXPECT_GT(fastestJoint(since(obs.states(), t_goal)), 0.1) << "the arm moved to it";

  // Its commands work; DISABLE on an arm without brakes stops and holds, motors on.
  const status_t before_commands = *obs.status();
  for (const char* c : {"enable", "resume", "disable"})
    ASSERT_EQ(run(lan.onLan(cli(stack, {"command", c})), (stack.dir() / "lan_cli.log").string()), 0);
  std::this_thread::sleep_for(1500ms);
  const status_t after_commands = *obs.status();
  EXPECT_EQ(after_commands.rejected_commands, before_commands.rejected_commands) << after_commands.last_rejection;
  EXPECT_EQ(after_commands.mode, +robot_state_t::MODE_HOLD) << "DISABLE without brakes must not drop the arm";
  EXPECT_NE(stack.daemon().log().find("DISABLE: the arm has no brakes (arm.brakes: false): stopping and holding instead"),
            std::string::npos)
      << stack.daemon().log();

  // The same signed message twice from the peer: the second is a replay.
  command_t stop;
  stop.utime = wallUs();
  stop.command = command_t::COMMAND_STOP;
  const std::vector<std::uint8_t> stop_bytes = signedBytes(stop, "COSMIK_COMMAND", "lan-tool");
  const status_t before_stop = *obs.status();
  ASSERT_TRUE(sendTo(fd, kLcmGroup, kLcmPort, shortDatagram("COSMIK_COMMAND", stop_bytes)));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(obs.status()->rejected_commands, before_stop.rejected_commands) << obs.status()->last_rejection;
  a.refusedFromLan("the STOP replayed", "COSMIK_COMMAND", stop_bytes, commands, "a replay");

  // A named estimator on the peer: its frames are taken (the robot PC's stays followed, being
  // listed first and fresh), a future stamp is not.
  const status_t before_frames = *obs.status();
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(sendTo(fd, kLcmGroup, kLcmPort, shortDatagram("COSMIK_HUMAN_CAPSULES", encoded(humanFrame("lan-estimator", wallUs(), 1)))));
    std::this_thread::sleep_for(40ms);
  }
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(obs.status()->rejected_human_capsules, before_frames.rejected_human_capsules) << obs.status()->last_rejection;
  EXPECT_EQ(obs.status()->human_source, "cosmik-human");
  a.refusedFromLan("the estimator's frame 90 ms ahead", "COSMIK_HUMAN_CAPSULES",
                   encoded(humanFrame("lan-estimator", wallUs() + 90'000, 1)), humans, "ms in the future");
  EXPECT_EQ(obs.status()->rejected_foreign, 0) << "nothing from the peer counted as foreign: " << obs.status()->last_rejection;
  close(fd);
}

}  // namespace
}  // namespace cosmik::test
