// cosmik-viz --log as a process: a recorded run (tests/tools/viz/synthetic_log.hpp) played into
// the page in headless chromium (tools/viz/web/viewer_check.cjs), which must draw the arm, the
// person and the plan, and follow its time slider. HTTP and the WebSocket on 127.0.0.1 only; a log
// needs no LCM, so no network namespace.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "tests/support/child_process.hpp"
#include "tests/support/scratch_dir.hpp"
#include "tests/tools/viz/synthetic_log.hpp"

namespace cosmik::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

/// The port the viewer says it serves on ("serving http://127.0.0.1:PORT/"); 0 until it does.
int servedPort(const ChildProcess& viewer) {
  std::smatch m;
  const std::string log = viewer.log();
  return std::regex_search(log, m, std::regex(R"(serving http://127\.0\.0\.1:(\d+)/)")) ? std::stoi(m[1]) : 0;
}

TEST(ViewerLog, PlaysARecordingWithATimeSlider) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "Debian's chromium is missing: tools/setup-deps installs it";
  ScratchDir dir("cosmik-viewer-log");
  const std::string log = (dir.path() / "run.lcmlog").string();
  static_cast<void>(writeSyntheticLog(log));
  ChildProcess viewer({COSMIK_VIZ_BIN, "--config", std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml", "--log", log,
                       "--listen", "127.0.0.1:0"},
                      (dir.path() / "viewer.log").string());
  int port = 0;
  for (int i = 0; i < 100 && port == 0 && viewer.running(); ++i) {
    std::this_thread::sleep_for(50ms);
    port = servedPort(viewer);
  }
  ASSERT_NE(port, 0) << viewer.log();
  EXPECT_NE(viewer.log().find("run.lcmlog: 1304 messages over 4.0 s"), std::string::npos) << viewer.log();

  const fs::path out = dir.path() / "check";
  ChildProcess check({"/usr/bin/env", std::string("NODE_PATH=") + COSMIK_VIZ_NODE_MODULES, "node",
                      std::string(COSMIK_SOURCE_DIR) + "/tools/viz/web/viewer_check.cjs", "--url",
                      "http://127.0.0.1:" + std::to_string(port) + "/", "--out", out.string(), "--min-frames", "10",
                      "--timeout-s", "40", "--seek-s", "1.5"},
                     (dir.path() / "check.log").string());
  const std::optional<int> rc = check.waitFor(60s);
  ASSERT_TRUE(rc.has_value()) << "viewer_check did not finish in 60 s\n" << check.log();
  std::printf("%s", check.log().c_str());
  EXPECT_EQ(*rc, 0) << check.log() << viewer.log();
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(out / "result.json"));
  EXPECT_EQ(r["human_capsules_drawn"], 2);
  EXPECT_EQ(r["plan_points_drawn"], 20);
  EXPECT_GT(r["robot_capsules_drawn"].get<int>(), 5);
  EXPECT_NEAR(r["seek"]["position_s"].get<double>(), 1.5, 0.05);
  EXPECT_TRUE(r["page_errors"].empty()) << r["page_errors"].dump();
  EXPECT_EQ(viewer.stop(SIGTERM, 5s), 0) << viewer.log();
}

TEST(ViewerLog, BadArgumentsNameTheFlag) {
  ScratchDir dir("cosmik-viewer-args");
  const std::string config = std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml";
  const auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), COSMIK_VIZ_BIN);
    ChildProcess p(args, (dir.path() / "out.log").string());
    const std::optional<int> rc = p.waitFor(10s);
    return std::make_pair(rc.value_or(-1), p.log());
  };
  auto [rc, text] = run({"--config", config, "--listen", "localhost:80"});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("--listen: 'localhost:80': the address must be an IPv4 address"), std::string::npos) << text;
  std::tie(rc, text) = run({"--config", config, "--log", (dir.path() / "missing.lcmlog").string()});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("--log: cannot read"), std::string::npos) << text;
  std::tie(rc, text) = run({"--config", (dir.path() / "none.yaml").string()});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("--config: "), std::string::npos) << text;
  std::tie(rc, text) = run({"--config", config, "--rate-hz", "0"});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("--rate-hz: must be in (0, 60]"), std::string::npos) << text;
  std::tie(rc, text) = run({"--config", config, "--web-root", dir.path().string()});
  EXPECT_EQ(rc, 2);
  EXPECT_NE(text.find("--web-root: no index.html"), std::string::npos) << text;
}

}  // namespace
}  // namespace cosmik::test
