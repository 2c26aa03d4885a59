// The kernel filter on LCM's receive socket, against the installed LCM in a private network
// namespace: this host's messages get through, fragments never do (and LCM 1.3.1's fragment
// bug is shown to be real: an unfiltered receiver dies of it), and everything refused reaches
// the monitor socket with where it came from.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <memory>
#include <thread>

#include <lcm/lcm-cpp.hpp>

#include "cosmik/goal_t.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/human_keypoints_t.hpp"
#include "cosmik/scene_t.hpp"

#include "daemon/lcm_io/lcm_input_filter.hpp"
#include "tests/support/lcm_datagrams.hpp"
#include "tests/support/private_netns.hpp"

namespace cosmik::daemon {
namespace {

using namespace std::chrono_literals;
using test::kLcmGroup;
using test::kLcmPort;

struct Counter {
  int messages = 0;
  void on(const lcm::ReceiveBuffer*, const std::string&) { ++messages; }
};

/// A subscriber of COSMIK_GOAL whose socket is confined as cosmikd's, and the monitor beside it.
struct FilteredReceiver {
  lcm::LCM lcm{test::kTestLcmUrl};
  Counter counter;
  const LcmEndpoint endpoint{kLcmGroup, kLcmPort};
  const LcmOrigins origins = resolveOrigins(LcmConfig{});
  std::unique_ptr<ForeignDatagrams> monitor;  ///< made after the confinement, which wants LCM's socket alone on the port

  FilteredReceiver() {
    lcm.subscribe("COSMIK_GOAL", &Counter::on, &counter);
    confineLcmReceiveSocket(endpoint, origins);
    monitor = std::make_unique<ForeignDatagrams>(endpoint, origins);
  }
  /// Handles LCM for `d`; how many messages came so far.
  int pump(std::chrono::milliseconds d) {
    const auto until = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < until) lcm.handleTimeout(10);
    return counter.messages;
  }
};

TEST(LcmUrl, GroupAndPortAreReadAndOthersRefused) {
  const LcmEndpoint e = parseLcmUrl("udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(e.group, kLcmGroup);
  EXPECT_EQ(e.port, kLcmPort);
  EXPECT_EQ(parseLcmUrl("udpm://239.1.2.3:9").port, 9);
  EXPECT_THROW((void)parseLcmUrl("memq://"), std::invalid_argument);
  EXPECT_THROW((void)parseLcmUrl("udpm://10.0.0.1:7667"), std::invalid_argument);  // not multicast
  EXPECT_THROW((void)parseLcmUrl("udpm://239.255.76.67:99999"), std::invalid_argument);
  EXPECT_THROW((void)parseLcmUrl("udpm://239.255.76.67?ttl=0"), std::invalid_argument);
}

/// LCM sends a message in one datagram when channel, NUL and message fit 65499 bytes
/// (LCM_SHORT_MESSAGE_MAX_SIZE, lcm/udpm_util.h); the filter refuses every other.
template <class Msg>
void expectOneDatagram(const Msg& largest, const std::string& channel) {
  EXPECT_LE(static_cast<std::size_t>(largest.getEncodedSize()) + channel.size() + 1, 65499U) << channel;
}

TEST(LcmInputFilter, EveryInputAtItsLargestFitsOneDatagram) {
  const std::string longest(64, 'x');  // MAX_STRING_LENGTH
  human_keypoints_t k;
  k.source = k.frame_id = longest;
  k.n_keypoints = human_keypoints_t::MAX_KEYPOINTS;
  k.name.assign(static_cast<std::size_t>(k.n_keypoints), longest);
  k.person_id.assign(static_cast<std::size_t>(k.n_keypoints), 0);
  k.p_m.assign(static_cast<std::size_t>(k.n_keypoints), {0.0, 0.0, 0.0});
  k.confidence.assign(static_cast<std::size_t>(k.n_keypoints), 1.0F);
  expectOneDatagram(k, "COSMIK_HUMAN_KEYPOINTS");
  human_capsules_t c;
  c.source = c.frame_id = longest;
  c.n_capsules = c.n_position_std = human_capsules_t::MAX_CAPSULES;
  c.p_a_m.assign(64, {0.0, 0.0, 0.0});
  c.p_b_m.assign(64, {0.0, 0.0, 0.0});
  c.radius_m.assign(64, 0.1);
  c.body_part.assign(64, 0);
  c.position_std_m.assign(64, 0.0);
  expectOneDatagram(c, "COSMIK_HUMAN_CAPSULES");
  scene_t s;
  s.frame_id = s.auth.client = longest;
  s.n_capsules = scene_t::MAX_CAPSULES;
  s.capsule_p_a_m.assign(64, {0.0, 0.0, 0.0});
  s.capsule_p_b_m.assign(64, {0.0, 0.0, 0.0});
  s.capsule_radius_m.assign(64, 0.1);
  s.n_spheres = scene_t::MAX_SPHERES;
  s.sphere_center_m.assign(64, {0.0, 0.0, 0.0});
  s.sphere_radius_m.assign(64, 0.1);
  s.n_boxes = scene_t::MAX_BOXES;
  s.box_center_m.assign(32, {0.0, 0.0, 0.0});
  s.box_quat_wxyz.assign(32, {1.0, 0.0, 0.0, 0.0});
  s.box_half_extents_m.assign(32, {0.1, 0.1, 0.1});
  expectOneDatagram(s, "COSMIK_SCENE");
  goal_t g;
  g.frame_id = g.auth.client = longest;
  g.n_joints = goal_t::MAX_JOINTS;
  g.q_rad.assign(16, 0.0);
  expectOneDatagram(g, "COSMIK_GOAL");
}

TEST(LcmInputFilter, AnInterfaceThatDoesNotExistIsNamed) {
  LcmConfig c;
  c.accept_interfaces = {"nosuchif0"};
  try {
    static_cast<void>(resolveOrigins(c));
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lcm.accept_from.interfaces: 'nosuchif0': no such interface"), std::string::npos) << e.what();
  }
}

TEST(LcmInputFilter, ThisHostsMessagesPassAndFragmentsGoToTheMonitor) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  FilteredReceiver rx;
  EXPECT_THROW(confineLcmReceiveSocket(rx.endpoint, rx.origins), std::runtime_error) << "two sockets on the port now: ambiguous";

  lcm::LCM tx(test::kTestLcmUrl);
  const std::vector<std::uint8_t> payload(40, 0x5A);
  ASSERT_EQ(tx.publish("COSMIK_GOAL", payload.data(), static_cast<unsigned>(payload.size())), 0);
  EXPECT_EQ(rx.pump(300ms), 1) << "a message of this host";
  EXPECT_FALSE(rx.monitor->next().has_value()) << "what passes is not reported";

  const int fd = test::udpSender(0);
  for (const auto& d : test::wrappingFragments("COSMIK_GOAL")) ASSERT_TRUE(test::sendTo(fd, kLcmGroup, kLcmPort, d));
  EXPECT_EQ(rx.pump(300ms), 1) << "no fragment reaches LCM";
  const std::optional<ForeignDatagram> first = rx.monitor->next();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(first->channel, "COSMIK_GOAL");
  EXPECT_EQ(first->why, "a fragment of a large LCM message (no cosmikd input is one)");
  EXPECT_NE(first->from.find(" on lo"), std::string::npos) << first->from;
  const std::optional<ForeignDatagram> second = rx.monitor->next();
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->channel, "") << "later fragments name no channel";
  ASSERT_TRUE(test::sendTo(fd, kLcmGroup, kLcmPort, {1, 2, 3}));
  std::this_thread::sleep_for(50ms);
  const std::optional<ForeignDatagram> junk = rx.monitor->next();
  ASSERT_TRUE(junk.has_value());
  EXPECT_EQ(junk->why, "not an LCM datagram");
  // A whole message by hand from this host passes like LCM's own.
  ASSERT_TRUE(test::sendTo(fd, kLcmGroup, kLcmPort, test::shortDatagram("COSMIK_GOAL", payload, 99)));
  EXPECT_EQ(rx.pump(300ms), 2);
  close(fd);
}

TEST(LcmFragmentBug, AnUnfilteredReceiverDiesOfItAndAFilteredOneNeverSeesIt) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // The installed library, as any LCM program uses it: a child that subscribes and handles.
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    lcm::LCM lcm(test::kTestLcmUrl);
    Counter c;
    lcm.subscribe("COSMIK_GOAL", &Counter::on, &c);
    const auto until = std::chrono::steady_clock::now() + 3s;
    while (std::chrono::steady_clock::now() < until) lcm.handleTimeout(10);
    _exit(0);
  }
  std::this_thread::sleep_for(500ms);  // subscribed (its receive thread runs)
  const int fd = test::udpSender(0);
  for (const auto& d : test::wrappingFragments("COSMIK_GOAL")) ASSERT_TRUE(test::sendTo(fd, kLcmGroup, kLcmPort, d));
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  const bool died = WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) != 0);
  EXPECT_TRUE(died) << "the installed LCM survived the wrapping fragment: it no longer has the bug this test reproduces";
  if (died)
    std::fprintf(stderr, "the unfiltered LCM receiver died of the fragment (%s %d), as lcm_udpm.c predicts\n",
                 WIFSIGNALED(status) ? "signal" : "exit", WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));

  // The same datagrams against a filtered receiver in this process (under ASan in the sanitized tree).
  FilteredReceiver rx;
  for (int i = 0; i < 10; ++i)
    for (const auto& d : test::wrappingFragments("COSMIK_GOAL")) ASSERT_TRUE(test::sendTo(fd, kLcmGroup, kLcmPort, d));
  EXPECT_EQ(rx.pump(500ms), 0);
  int refused = 0;
  while (rx.monitor->next()) ++refused;
  EXPECT_EQ(refused, 20);
  close(fd);
}

}  // namespace
}  // namespace cosmik::daemon
