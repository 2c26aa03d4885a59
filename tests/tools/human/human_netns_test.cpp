// The real cosmik-human binary inside a private network namespace: an LCM subscriber receives
// its frames (decoded through decodeChecked) at 20-30 Hz, valid, with sequence gaps only where
// frames were dropped; SIGTERM ends it cleanly with a summary.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "lcmtypes/wire_check.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/private_netns.hpp"

namespace cosmik::human {
namespace {

using Clock = std::chrono::steady_clock;
using test::ChildProcess;
using test::kTestLcmUrl;

template <class Msg>
struct Receiver {
  std::vector<Msg> messages;
  std::vector<double> arrival_s;
  int rejected = 0;
  Clock::time_point t0 = Clock::now();
  void onRaw(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    Msg m;
    if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) {
      ++rejected;
      return;
    }
    messages.push_back(std::move(m));
    arrival_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
};

/// Starts cosmik-human on the test URL; stdout and stderr go to `<TempDir>/<stem>.stdout`, `.stderr`.
ChildProcess startHuman(std::vector<std::string> args, const std::string& stem) {
  args.insert(args.begin(), {COSMIK_HUMAN_BIN, "--lcm-url", kTestLcmUrl});
  const std::string base = ::testing::TempDir() + stem;
  return ChildProcess(std::move(args), base + ".stdout", base + ".stderr");
}

void spin(lcm::LCM& lcm, ChildProcess& child, std::chrono::seconds limit) {
  const auto deadline = Clock::now() + limit;
  while (Clock::now() < deadline) {
    lcm.handleTimeout(50);
    if (const std::optional<int> code = child.waitFor(std::chrono::milliseconds(0))) {
      // Drain the datagrams still queued on the socket before judging the exit.
      while (lcm.handleTimeout(100) > 0) {
      }
      ASSERT_GE(*code, 0) << "cosmik-human died of signal " << -*code;
      EXPECT_EQ(*code, 0) << child.stderrLog();
      return;
    }
  }
  FAIL() << "cosmik-human did not finish within " << limit.count() << " s";
}

double rateHz(const std::vector<double>& t_s) {
  return t_s.size() < 2 ? 0.0 : static_cast<double>(t_s.size() - 1) / (t_s.back() - t_s.front());
}

TEST(HumanNetns, PublishesValidCapsulesAt20To30Hz) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  lcm::LCM lcm(kTestLcmUrl);
  ASSERT_TRUE(lcm.good());
  Receiver<human_capsules_t> rx;
  lcm.subscribe("COSMIK_HUMAN_CAPSULES", &Receiver<human_capsules_t>::onRaw, &rx);
  ChildProcess child = startHuman({"--script", "block-rest", "--seconds", "4", "--seed", "3"}, "human_netns_capsules");
  spin(lcm, child, std::chrono::seconds(30));
  EXPECT_EQ(rx.rejected, 0);
  ASSERT_GE(rx.messages.size(), 80U) << child.stderrLog();
  const double rate = rateHz(rx.arrival_s);
  std::printf("received %zu frames at %.2f Hz (arrival clock)\n", rx.messages.size(), rate);
  EXPECT_GE(rate, 20.0);
  EXPECT_LE(rate, 30.0);
  std::int64_t gaps = 0;
  for (std::size_t i = 0; i < rx.messages.size(); ++i) {
    const human_capsules_t& m = rx.messages[i];
    EXPECT_EQ(m.source, "cosmik-human");
    EXPECT_EQ(m.frame_id, "world");
    EXPECT_GE(m.n_capsules, 1);
    EXPECT_LE(m.n_capsules, 15);
    for (int c = 0; c < m.n_capsules; ++c) {
      const auto k = static_cast<std::size_t>(c);
      EXPECT_GT(m.radius_m[k], 0.0);
      for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::isfinite(m.p_a_m[k][static_cast<std::size_t>(a)] + m.p_b_m[k][static_cast<std::size_t>(a)]));
    }
    if (i > 0) {
      const human_capsules_t& prev = rx.messages[i - 1];
      ASSERT_GT(m.sequence, prev.sequence);
      gaps += m.sequence - prev.sequence - 1;
      // utime is the capture time: 40 ms per sequence step at 25 Hz.
      EXPECT_EQ(m.utime - prev.utime, (m.sequence - prev.sequence) * 40'000);
    }
  }
  // The summary's dropped count equals the gaps the subscriber saw (nothing is lost on loopback).
  const std::string summary = child.stderrLog();
  EXPECT_NE(summary.find("dropped " + std::to_string(gaps) + " "), std::string::npos) << summary;
  std::printf("%s", summary.c_str());
}

TEST(HumanNetns, KeypointsOutputAndCleanSigterm) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  lcm::LCM lcm(kTestLcmUrl);
  ASSERT_TRUE(lcm.good());
  Receiver<human_keypoints_t> rx;
  lcm.subscribe("COSMIK_HUMAN_KEYPOINTS", &Receiver<human_keypoints_t>::onRaw, &rx);
  ChildProcess child =
      startHuman({"--script", "ring", "--output", "keypoints", "--rate-hz", "20", "--print"}, "human_netns_keypoints");
  const auto until = Clock::now() + std::chrono::milliseconds(2500);
  while (Clock::now() < until) lcm.handleTimeout(50);
  EXPECT_EQ(child.stop(SIGTERM, std::chrono::seconds(5)), 0) << "SIGTERM must end cosmik-human with exit 0";
  const std::string err = child.stderrLog();
  EXPECT_NE(err.find("cosmik-human: published "), std::string::npos) << err;
  ASSERT_GE(rx.messages.size(), 30U);
  const double rate = rateHz(rx.arrival_s);
  std::printf("keypoints: received %zu frames at %.2f Hz\n", rx.messages.size(), rate);
  EXPECT_GE(rate, 17.0);  // 20 Hz minus ~3 % dropped frames
  EXPECT_LE(rate, 21.0);
  for (const human_keypoints_t& m : rx.messages) {
    EXPECT_EQ(m.n_keypoints, 17);
    for (float c : m.confidence) EXPECT_TRUE(c >= 0.0F && c <= 1.0F);
  }
  // --print: one line per published frame.
  const std::string out = child.log();
  const auto lines = static_cast<std::size_t>(std::count(out.begin(), out.end(), '\n'));
  EXPECT_GE(lines, rx.messages.size());
  EXPECT_EQ(out.rfind("seq=", 0), 0U);
}

}  // namespace
}  // namespace cosmik::human
