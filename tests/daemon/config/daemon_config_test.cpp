// cosmikd's configuration: the shipped files load, and every kind of mistake is one error that
// names the key and the reason.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "daemon/config/daemon_config.hpp"

namespace cosmik::daemon {
namespace {

namespace fs = std::filesystem;

std::string source(const std::string& rel) { return std::string(COSMIK_SOURCE_DIR) + "/" + rel; }

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The simulated-arm config with `from` replaced by `to` (which must occur), written to a temp file.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = slurp(source("daemon/cosmikd_sim.yaml"));
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  const fs::path p = fs::temp_directory_path() / ("cosmikd_config_test_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

/// The error loading `path` gives ("" when it loads).
std::string errorOf(const std::string& path) {
  try {
    static_cast<void>(loadDaemonConfig(path));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DaemonConfig, ShippedFilesLoadWithTheirDocumentedValues) {
  const DaemonConfig prod = loadDaemonConfig(source("systemd/cosmikd.yaml"));
  EXPECT_EQ(prod.robot.model.dof(), 7);
  EXPECT_EQ(prod.arm.buses.at(0).uri, "socketcan:can0");
  EXPECT_TRUE(prod.require_rt);
  EXPECT_FALSE(prod.accept_remote_commands);
  EXPECT_EQ(prod.torque_thread.fifo_priority, 80);
  EXPECT_EQ(prod.torque_loop.missed_reply_limit, 5u);
  EXPECT_EQ(prod.lcm.url, "udpm://239.255.76.67:7667?ttl=0");
  EXPECT_EQ(prod.planner.samples, 1000);

  const DaemonConfig sim = loadDaemonConfig(source("daemon/cosmikd_sim.yaml"));
  EXPECT_EQ(sim.arm.buses.at(0).uri, "loopback:cosmik-arm:0/2");
  EXPECT_FALSE(sim.require_rt);
  EXPECT_TRUE(sim.accept_remote_commands);
  EXPECT_EQ(sim.torque_loop.pd_location, PdLocation::kHost);
  EXPECT_EQ(sim.human.stale_policy, StaleHumanPolicy::kStop);
}

TEST(DaemonConfig, EveryMistakeNamesItsKey) {
  struct Case {
    std::string from, to, expected;  // expected: regex on the message
  };
  const std::vector<Case> cases = {
      {"robot: panda", "robot: nosuchrobot", "robot: .*nosuchrobot"},
      {"  priority: 80 ", "  priority: high ", "torque_loop.priority: expected a whole number, got 'high'"},
      {"  priority: 80 ", "  priority: 120 ", "torque_loop.priority: must be 0 .* or 1..99"},
      {"  missed_reply_limit: 20", "  missed_reply_limit: 0", "torque_loop.missed_reply_limit: must be >= 1"},
      {"  missed_reply_limit: 20", "  pd_location: elsewhere", "torque_loop.pd_location: expected one of host, motor"},
      {"  stale_policy: stop", "  stale_policy: ignore", "human.stale_policy: expected one of stop, inflate"},
      {"  stale_policy: stop", "  stale_polcy: stop", "human.stale_polcy: unknown key"},
      {"require_rt: false", "require_rt: maybe", "require_rt: expected true or false"},
      {"accept_remote_commands: true", "accept_remote_commands: [1]", "accept_remote_commands: expected true or false, got a list"},
      {"    - {joint: panda_joint7, bus: arm0, command_id: 0x07, reply_id: 0x17, model: DM4340}\n", "",
       "arm.motors: 6 motors for a robot with 7 joints"},
      {"command_id: 0x07, reply_id: 0x17", "command_id: 0x06, reply_id: 0x17", "arm.motors\\[6\\].command_id"},
      {"bus: arm0, command_id: 0x07", "bus: arm9, command_id: 0x07", "arm.motors\\[6\\].bus"},
      {"human:\n", "human:\n  box: {min_m: [0, 0, 0], max_m: [1, -1, 1]}\n", "human.box.max_m: must exceed min_m"},
      {"human:\n", "human:\n  max_age_ms: -5\n", "human.max_age_ms: must be > 0"},
      {"    samples: 512", "    samples: 0", "planner.mppi.samples"},
      {"planner:\n", "planner:\n  priority: 90\n", "planner.priority: must be below the torque thread's \\(80\\)"},
      {"human:\n", "planner:\n  priority: 0\nhuman:\n", "planner: given twice"},
      {"human:\n", "human:\n  body_model: {min_confidence: 2}\n", "human.body_model.min_confidence"},
      {"human:\n", "lcm:\n  robot_state_rate_hz: 50\nhuman:\n", "lcm.robot_state_rate_hz: must be in \\[100, 1000\\]"},
      {"human:\n", "scene:\n  capsules: [{p0_m: [0, 0, 0], p1_m: [1, 0], radius_m: 0.1}]\nhuman:\n",
       "scene.capsules\\[0\\].p1_m: expected 3 numbers"},
      {"human:\n", "scene:\n  boxes: [{center_m: [0, 0, 0], half_extents_m: [1, 1, 1], quat_wxyz: [2, 0, 0, 0]}]\nhuman:\n",
       "scene.boxes\\[0\\].quat_wxyz: expected a unit quaternion"},
      // A list as a key inside a section another module's loader reads: still invalid_argument.
      {"  period_us: 1000", "  [period_us]: 1000", "line 8, column 3: bad conversion"},
  };
  for (const Case& c : cases) {
    const std::string path = variant(c.from, c.to);
    const std::string e = errorOf(path);
    EXPECT_TRUE(std::regex_search(e, std::regex(c.expected))) << "edit '" << c.to << "' gave: '" << e << "'";
    // The message starts with the file, so a user knows which one to fix.
    EXPECT_EQ(e.rfind(path, 0), 0u) << e;
    fs::remove(path);
  }
}

TEST(DaemonConfig, MissingFileAndMissingArmAreClearErrors) {
  EXPECT_NE(errorOf("/nonexistent/cosmikd.yaml").find("cannot read the file"), std::string::npos);
  const fs::path p = fs::temp_directory_path() / "cosmikd_config_test_noarm.yaml";
  std::ofstream(p) << "robot: panda\n";
  EXPECT_NE(errorOf(p.string()).find("arm: required"), std::string::npos);
  std::ofstream(p) << "robot: panda\narm: [\n";
  EXPECT_NE(errorOf(p.string()).find("not valid YAML"), std::string::npos);
  fs::remove(p);
}

TEST(DaemonConfig, StaticSceneIsReadInTheWorldFrame) {
  const std::string path = variant("human:\n",
                                   "scene:\n  capsules: [{p0_m: [0.5, 0, 0], p1_m: [0.5, 0, 0.3], radius_m: 0.05}]\n"
                                   "  spheres: [{center_m: [0.3, 0.3, 0.2], radius_m: 0.1}]\n"
                                   "  boxes: [{center_m: [0.6, -0.2, 0.1], half_extents_m: [0.1, 0.2, 0.05], quat_wxyz: [0.7071068, 0, 0, 0.7071068]}]\n"
                                   "human:\n");
  const DaemonConfig c = loadDaemonConfig(path);
  ASSERT_EQ(c.static_scene.capsules.size(), 1u);
  EXPECT_DOUBLE_EQ(c.static_scene.capsules[0].p1.z(), 0.3);
  ASSERT_EQ(c.static_scene.spheres.size(), 1u);
  EXPECT_DOUBLE_EQ(c.static_scene.spheres[0].radius, 0.1);
  ASSERT_EQ(c.static_scene.boxes.size(), 1u);
  // 90 degrees about z: the box's x axis points along world y.
  EXPECT_NEAR((c.static_scene.boxes[0].X_frame_box.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-6);
  fs::remove(path);
}

}  // namespace
}  // namespace cosmik::daemon
