// cosmik-bench --trajectory DIR --html: a trial's self-contained replay opened from disk in
// headless chromium (tools/viz/web/viewer_check.cjs): no JavaScript error, the arm drawn (every
// robot capsule), the canvas lit, and the time slider moves the replay.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "planner/model/robot_description.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/scratch_dir.hpp"

namespace cosmik::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

TEST(BenchHtml, ATrialsReplayOpensInABrowserAndShowsTheArm) {
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "Debian's chromium is missing: tools/setup-deps installs it";
  ScratchDir dir("cosmik-bench-html");
  const fs::path traj = dir.path() / "traj";
  // A fixed planner latency keeps the short episode reproducible on a loaded machine.
  ChildProcess bench({COSMIK_BENCH_BIN, "--scenario", "s2_capsule", "--method", "cosmik", "--trials", "1", "--latency-ms",
                      "10", "--trajectory", traj.string(), "--html"},
                     (dir.path() / "bench.log").string());
  const std::optional<int> bench_rc = bench.waitFor(120s);
  ASSERT_TRUE(bench_rc.has_value()) << bench.log();
  ASSERT_EQ(*bench_rc, 0) << bench.log();
  const fs::path html = traj / "s2_capsule_cosmik_seed1.html";
  ASSERT_TRUE(fs::exists(html)) << bench.log();
  {
    std::ifstream in(html);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // Self-contained: the page's script and style inlined, nothing to fetch.
    EXPECT_EQ(text.find("src=\"viz.js\""), std::string::npos);
    EXPECT_EQ(text.find("href=\"viz.css\""), std::string::npos);
    EXPECT_NE(text.find("window.COSMIK_RECORDING = "), std::string::npos);
  }

  const fs::path out = dir.path() / "check";
  ChildProcess check({"/usr/bin/env", std::string("NODE_PATH=") + COSMIK_VIZ_NODE_MODULES, "node",
                      std::string(COSMIK_SOURCE_DIR) + "/tools/viz/web/viewer_check.cjs", "--url", "file://" + html.string(),
                      "--out", out.string(), "--expect", "robot", "--min-frames", "5", "--timeout-s", "30", "--seek-s", "1.0"},
                     (dir.path() / "check.log").string());
  const std::optional<int> rc = check.waitFor(60s);
  ASSERT_TRUE(rc.has_value()) << check.log();
  std::printf("%s", check.log().c_str());
  EXPECT_EQ(*rc, 0) << check.log();
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(out / "result.json"));
  const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  EXPECT_EQ(r["robot_capsules_drawn"].get<std::size_t>(), robot.capsules.size());
  EXPECT_EQ(r["scene_objects_drawn"], 6);  // s2's capsule and the work cell's five (tools/scenarios/scenes/workcell.yaml)
  EXPECT_EQ(r["scene_counts"]["goal"], 1);
  EXPECT_NEAR(r["seek"]["position_s"].get<double>(), 1.0, 0.05);
  EXPECT_GE(r["canvas"]["lit_fraction"].get<double>(), 0.03);
  EXPECT_TRUE(r["page_errors"].empty()) << r["page_errors"].dump();
  EXPECT_TRUE(fs::exists(out / "screenshot.png"));
}

}  // namespace
}  // namespace cosmik::test
