// lcm-logplayer (Debian's liblcm-bin) replays a black-box file: a subscriber receives every cycle,
// byte for byte as the file holds it, and decodes it as black_box_cycle_t. Inside a private network
// namespace (tests/support/private_netns.hpp) with ttl=0, so nothing leaves the machine.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include <lcm/eventlog.h>
#include <lcm/lcm-cpp.hpp>

#include "tests/daemon/lcm_io/black_box_samples.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/private_netns.hpp"

namespace cosmik::test::black_box {
namespace {

using Bytes = std::vector<std::uint8_t>;

/// The payload of every event in the file at `path`.
std::vector<Bytes> payloads(const std::string& path) {
  std::vector<Bytes> out;
  lcm_eventlog_t* log = lcm_eventlog_create(path.c_str(), "r");
  if (log == nullptr) return out;
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    const auto* p = static_cast<const std::uint8_t*>(e->data);
    out.emplace_back(p, p + e->datalen);
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  return out;
}

struct Receiver {
  std::vector<Bytes> raw;
  std::vector<black_box_cycle_t> decoded;
  int undecodable = 0;
  void onMessage(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    const auto* p = static_cast<const std::uint8_t*>(rbuf->data);
    raw.emplace_back(p, p + rbuf->data_size);
    black_box_cycle_t m;
    if (lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok)
      decoded.push_back(std::move(m));
    else
      ++undecodable;
  }
};

TEST(BlackBoxReplay, LogplayerReplaysEveryCycleToASubscriber) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  ASSERT_STRNE(COSMIK_LCM_LOGPLAYER, "") << "lcm-logplayer not found at configure time: install liblcm-bin (tools/setup-deps)";
  ScratchDir scratch(kScratchPrefix);
  const std::string path = writeFaultLog(scratch.path());
  ASSERT_FALSE(path.empty());
  const std::vector<Bytes> in_file = payloads(path);
  ASSERT_EQ(in_file.size(), 2501u);

  lcm::LCM lcm(kTestLcmUrl);
  ASSERT_TRUE(lcm.good()) << "LCM could not open " << kTestLcmUrl;
  Receiver rx;
  ASSERT_NE(lcm.subscribe(daemon::kBlackBoxChannel, &Receiver::onMessage, &rx), nullptr);
  ASSERT_GE(lcm.handleTimeout(0), 0);  // the socket has joined the group before the player starts

  // At recorded speed: 2.5 s of cycles.
  ChildProcess player({COSMIK_LCM_LOGPLAYER, std::string("--lcm-url=") + kTestLcmUrl, path},
                      (scratch.path() / "lcm-logplayer.log").string());
  // Liveness bounds only: on a loaded machine delivery still comes within milliseconds.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::optional<std::chrono::steady_clock::time_point> player_done;
  std::optional<int> exit_code;
  while (rx.raw.size() < in_file.size() && std::chrono::steady_clock::now() < give_up) {
    ASSERT_GE(lcm.handleTimeout(100), 0);
    if (!exit_code) {
      exit_code = player.waitFor(std::chrono::milliseconds(0));
      if (exit_code) player_done = std::chrono::steady_clock::now();
    }
    if (player_done && std::chrono::steady_clock::now() - *player_done > std::chrono::seconds(3)) break;  // nothing more comes
  }
  if (!exit_code) exit_code = player.waitFor(std::chrono::seconds(10));
  EXPECT_EQ(exit_code, std::optional<int>(0)) << player.log();

  ASSERT_EQ(rx.raw.size(), in_file.size()) << "every cycle of the file arrives";
  EXPECT_EQ(rx.undecodable, 0);
  ASSERT_EQ(rx.decoded.size(), in_file.size());
  for (std::size_t i = 0; i < in_file.size(); ++i) {
    ASSERT_EQ(rx.raw[i], in_file[i]) << "message " << i << " differs from the file's";
    const black_box_cycle_t& m = rx.decoded[i];
    ASSERT_EQ(m.cycle, 1000 + static_cast<std::int64_t>(i));
    ASSERT_EQ(m.n_joints, kDof);
    ASSERT_EQ(m.q_rad[3], expectedQ(static_cast<std::uint64_t>(m.cycle), 3));
  }
  EXPECT_EQ(rx.decoded[2000].events, static_cast<std::int32_t>(daemon::kEventFault | daemon::kEventModeChanged));
}

}  // namespace
}  // namespace cosmik::test::black_box
