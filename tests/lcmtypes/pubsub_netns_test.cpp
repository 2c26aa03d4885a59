// A human_capsules_t published over LCM's UDP multicast arrives intact at a subscriber of the
// same process. Multicast is only ever used inside a private network namespace with ttl=0
// (tests/support/private_netns.hpp), where nothing can leave the machine.
#include <gtest/gtest.h>

#include <chrono>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "cosmik/human_capsules_t.hpp"
#include "tests/lcmtypes/sample_messages.hpp"
#include "tests/support/private_netns.hpp"

namespace {

using cosmik::test::kTestLcmUrl;
constexpr const char* kChannel = "COSMIK_HUMAN_CAPSULES";

struct Receiver {
  int count = 0;
  cosmik::human_capsules_t last;
  void onMessage(const lcm::ReceiveBuffer*, const std::string&, const cosmik::human_capsules_t* msg) {
    ++count;
    last = *msg;
  }
};

TEST(LcmPubSub, HumanCapsulesArriveIntactInPrivateNetns) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  lcm::LCM lcm(kTestLcmUrl);
  ASSERT_TRUE(lcm.good()) << "LCM could not open " << kTestLcmUrl;
  Receiver rx;
  ASSERT_NE(lcm.subscribe(kChannel, &Receiver::onMessage, &rx), nullptr);

  const cosmik::human_capsules_t sent = cosmik::lcmtypes::samples::makeCapsules(2, true);
  // Liveness bound only: on a loaded machine delivery is still expected within milliseconds.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (rx.count == 0 && std::chrono::steady_clock::now() < deadline) {
    ASSERT_EQ(lcm.publish(kChannel, &sent), 0);
    ASSERT_GE(lcm.handleTimeout(200), 0);
  }
  ASSERT_GE(rx.count, 1) << "no message came back over " << kTestLcmUrl;
  const cosmik::human_capsules_t& got = rx.last;
  EXPECT_EQ(got.utime, sent.utime);
  EXPECT_EQ(got.source, sent.source);
  EXPECT_EQ(got.sequence, sent.sequence);
  EXPECT_EQ(got.frame_id, sent.frame_id);
  EXPECT_EQ(got.n_capsules, sent.n_capsules);
  EXPECT_EQ(got.p_a_m, sent.p_a_m);
  EXPECT_EQ(got.p_b_m, sent.p_b_m);
  EXPECT_EQ(got.radius_m, sent.radius_m);
  EXPECT_EQ(got.body_part, sent.body_part);
  EXPECT_EQ(got.n_position_std, sent.n_position_std);
  EXPECT_EQ(got.position_std_m, sent.position_std_m);
}

}  // namespace
