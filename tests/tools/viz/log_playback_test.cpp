#include "tools/viz/log_playback.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/scratch_dir.hpp"
#include "tests/tools/viz/synthetic_log.hpp"

namespace cosmik::viz {
namespace {

using namespace std::chrono_literals;
using Clock = LogPlayback::Clock;

TEST(LogPlayback, ReadsEveryDrawnChannelOfALog) {
  test::ScratchDir dir("cosmik-viz-log");
  const std::string path = (dir.path() / "run.lcmlog").string();
  const int events = test::writeSyntheticLog(path);
  ChannelStore store(daemon::LcmChannels{});
  EXPECT_EQ(loadLog(path, store), events);
  EXPECT_EQ(store.robot_state.received(), 801);
  EXPECT_EQ(store.plan.received(), 201);
  EXPECT_EQ(store.human.received(), 101);
  const auto [first_us, last_us] = store.timeSpan();
  EXPECT_EQ(last_us - first_us, 4'000'000);
}

TEST(LogPlayback, BadFilesAreRefusedWithTheirName) {
  test::ScratchDir dir("cosmik-viz-log");
  const std::string path = (dir.path() / "not_a_log.txt").string();
  std::ofstream(path) << "hello\n";
  ChannelStore store(daemon::LcmChannels{});
  try {
    static_cast<void>(loadLog(path, store));
    FAIL() << "a text file was taken as a log";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--log: '" + path + "'"), std::string::npos) << e.what();
  }
}

TEST(LogPlayback, PlaysSeeksPausesAndStopsAtTheEnd) {
  const auto t0 = Clock::now();
  LogPlayback p(1'000'000, 5'000'000, t0);
  EXPECT_EQ(p.position(t0), 1'000'000);
  EXPECT_EQ(p.position(t0 + 1s), 2'000'000);
  EXPECT_TRUE(p.onPageText(R"({"seek_s": 2.5})", t0 + 1s));
  EXPECT_EQ(p.position(t0 + 1s), 3'500'000);
  EXPECT_TRUE(p.onPageText(R"({"play": false})", t0 + 1500ms));
  EXPECT_EQ(p.position(t0 + 10s), 4'000'000);  // paused
  EXPECT_TRUE(p.onPageText(R"({"speed": 2})", t0 + 10s));
  EXPECT_TRUE(p.onPageText(R"({"play": true})", t0 + 10s));
  EXPECT_EQ(p.position(t0 + 10s + 250ms), 4'500'000);
  EXPECT_EQ(p.position(t0 + 20s), 5'000'000);  // the end: stops there
  EXPECT_FALSE(p.state(t0 + 20s)["playing"].get<bool>());
  EXPECT_TRUE(p.onPageText(R"({"seek_s": -3})", t0 + 20s));
  EXPECT_EQ(p.position(t0 + 20s), 1'000'000);  // clamped to the start
}

TEST(LogPlayback, PageTextThatIsNoRequestChangesNothing) {
  const auto t0 = Clock::now();
  LogPlayback p(0, 1'000'000, t0);
  for (const char* text : {"", "not json", "[1,2]", R"({"seek_s": "x"})", R"({"speed": 0})", R"({"speed": 1e9})", R"({"other": 1})"})
    EXPECT_FALSE(p.onPageText(text, t0)) << text;
  EXPECT_TRUE(p.state(t0)["playing"].get<bool>());
  EXPECT_EQ(p.state(t0)["speed"].get<double>(), 1.0);
}

}  // namespace
}  // namespace cosmik::viz
