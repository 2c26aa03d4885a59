// cosmik-viz against the whole stack: cosmikd, cosmik-simarm and cosmik-human in a private
// network namespace, the viewer subscribed beside them, and Debian's chromium (headless, driven by
// puppeteer-core: tools/viz/web/viewer_check.cjs) loading the page while the arm moves to a goal.
// The daemon publishes its optional rollouts_t (lcm.rollouts_rate_hz). The page must have
// received robot states, plans, rollouts and human capsules, drawn them (object counts in its
// scene graph), lit its canvas and thrown no JavaScript error. The screenshot and
// result.json stay in COSMIK_VIEWER_OUT (default <build>/viewer-check); tools/viewer-check runs
// this test outside ctest.
#include <gtest/gtest.h>

#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cosmik/rollouts_t.hpp"
#include "daemon/config/daemon_config.hpp"
#include "tests/integration/cosmikd_stack.hpp"
#include "tests/support/private_netns.hpp"

namespace cosmik::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr const char* kViewerListen = "127.0.0.1:8765";  // the namespace's own loopback: always free

fs::path outputDir() {
  const char* out = std::getenv("COSMIK_VIEWER_OUT");
  return out != nullptr && out[0] != 0 ? fs::path(out) : fs::path(COSMIK_VIEWER_DEFAULT_OUT);
}

TEST(ViewerNetns, PageDrawsTheArmThePersonAndThePlanFromTheLiveStack) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  ASSERT_TRUE(fs::exists("/usr/bin/chromium")) << "Debian's chromium is missing: tools/setup-deps installs it";
  const fs::path out = outputDir();
  fs::create_directories(out);
  fs::remove(out / "result.json");
  fs::remove(out / "screenshot.png");

  StackOptions options;
  options.config_edits.emplace_back("require_rt: false", "lcm: {rollouts_rate_hz: 5}\nrequire_rt: false");
  DaemonStack stack("viewer", options);
  DaemonObserver obs;
  ChildProcess viewer({binary("cosmik-viz"), "--config", stack.config(), "--listen", kViewerListen},
                      (stack.dir() / "viewer.log").string());
  ASSERT_TRUE(running(obs)) << stack.logs();
  // A goal across the arm's workspace, so that plans lead somewhere and the arm moves.
  ASSERT_TRUE(sendGoal(obs, poseGoal(1, 0.45, -0.35, 0.25))) << stack.logs();
  ASSERT_TRUE(waitForMotion(obs, 0.05, 10s)) << stack.logs();

  ChildProcess check({"/usr/bin/env", std::string("NODE_PATH=") + COSMIK_VIZ_NODE_MODULES, "node",
                      std::string(COSMIK_SOURCE_DIR) + "/tools/viz/web/viewer_check.cjs", "--url",
                      std::string("http://") + kViewerListen + "/", "--out", out.string(), "--expect", "robot,human,plan,rollouts", "--min-frames", "40",
                      "--timeout-s", "40"},
                     (stack.dir() / "viewer_check.log").string());
  const std::optional<int> rc = check.waitFor(60s);
  ASSERT_TRUE(rc.has_value()) << "viewer_check did not finish in 60 s\n" << check.log();
  std::printf("%s", check.log().c_str());
  EXPECT_EQ(*rc, 0) << check.log() << viewer.log();
  ASSERT_TRUE(fs::exists(out / "result.json")) << check.log();
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(out / "result.json"));

  // What the page received: frames with robot state, a plan and the person in them.
  EXPECT_GE(r["frames_received"].get<int>(), 40);
  EXPECT_GT(r["frames_with"]["robot"].get<int>(), 0);
  EXPECT_GT(r["frames_with"]["plan"].get<int>(), 0);
  EXPECT_GT(r["frames_with"]["human"].get<int>(), 0);
  EXPECT_GT(r["frames_with"]["rollouts"].get<int>(), 0);
  // What it drew: every robot capsule of the daemon's robot, the person's capsules, the plan's
  // TCP path and the goal, counted in the page's scene graph.
  const daemon::DaemonConfig config = daemon::loadDaemonConfig(stack.config());
  EXPECT_EQ(r["robot_capsules_drawn"].get<int>(), static_cast<int>(config.robot.capsules.size()));
  EXPECT_EQ(r["scene_counts"]["robot"].get<int>(), static_cast<int>(config.robot.capsules.size()));
  const std::optional<human_capsules_t> person = obs.human();
  ASSERT_TRUE(person.has_value());
  EXPECT_EQ(r["human_capsules_drawn"].get<int>(), person->n_capsules);
  EXPECT_GT(r["plan_points_drawn"].get<int>(), 2);
  // A handful of the planner's rollouts, one line each.
  EXPECT_GT(r["rollouts_drawn"].get<int>(), 0);
  EXPECT_LE(r["rollouts_drawn"].get<int>(), rollouts_t::MAX_ROLLOUTS);
  std::printf("viewer: %d rollouts drawn\n", r["rollouts_drawn"].get<int>());
  EXPECT_EQ(r["scene_counts"]["goal"].get<int>(), 1);
  // Not blank: a fair part of the canvas lit, in many colours (the arm's clearance scale, the person).
  EXPECT_GE(r["canvas"]["lit_fraction"].get<double>(), 0.05);
  EXPECT_GE(r["canvas"]["distinct_colors"].get<int>(), 12);
  EXPECT_TRUE(r["page_errors"].empty()) << r["page_errors"].dump();
  ASSERT_TRUE(fs::exists(out / "screenshot.png"));
  EXPECT_GT(fs::file_size(out / "screenshot.png"), 20'000u);
  std::printf("viewer: screenshot %s\n", (out / "screenshot.png").c_str());

  // The viewer only listened: it stops cleanly and the daemon never refused anything from it.
  EXPECT_EQ(viewer.stop(SIGTERM, 5s), 0) << viewer.log();
  const status_t s = *obs.status();
  EXPECT_EQ(s.rejected_foreign + s.rejected_goals + s.rejected_commands + s.rejected_scenes, 0) << s.last_rejection;
}

}  // namespace
}  // namespace cosmik::test
