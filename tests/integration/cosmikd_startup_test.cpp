// cosmikd refuses to start, with one clear message and a distinct exit code, when its
// configuration is bad (2) or its arm cannot be brought up (1): nothing moves in either case.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/support/child_process.hpp"
#include "tests/support/private_netns.hpp"
#include "tests/support/test_operator_key.hpp"

namespace cosmik::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

/// The simulated-arm config with `from` (or, given `until`, the text from `from` up to `until`)
/// replaced by `to`, written to a temp folder beside the test operator key.
std::string simConfigWith(const std::string& from, const std::string& to, const std::string& name,
                          const std::string& until = "") {
  std::ifstream in(std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto pos = s.find(from);
  const auto end = pos == std::string::npos || until.empty() ? pos + from.size() : s.find(until, pos);
  EXPECT_TRUE(pos != std::string::npos && end != std::string::npos) << from << " ... " << until;
  if (pos != std::string::npos && end != std::string::npos) s.replace(pos, end - pos, to);
  const fs::path dir = fs::temp_directory_path() / ("cosmikd_startup_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  static_cast<void>(writeTestOperatorKey(dir));
  const fs::path p = dir / "cosmikd.yaml";
  std::ofstream(p) << s;
  return p.string();
}

/// Runs cosmikd on `config` to its end; returns its exit code and output.
std::pair<int, std::string> runDaemon(const std::string& config) {
  ChildProcess d({std::string(COSMIK_BIN_DIR) + "/cosmikd", "--config", config}, config + ".log");
  const std::optional<int> rc = d.waitFor(20s);
  const int code = rc ? *rc : d.stop(SIGKILL, 1s);
  return {code, d.log()};
}

TEST(CosmikdStartup, ABadConfigurationExitsTwoNamingTheKey) {
  const std::string config = simConfigWith("  priority: 80 ", "  priority: urgent ", "badkey");
  const auto [rc, log] = runDaemon(config);
  EXPECT_EQ(rc, 2) << log;
  EXPECT_NE(log.find("torque_loop.priority: expected a whole number, got 'urgent'"), std::string::npos) << log;
  fs::remove_all(fs::path(config).parent_path());
}

TEST(CosmikdStartup, AMissingRequiredKeyExitsTwoNamingIt) {
  // The whole list removed: `arm.motors` absent (a renamed key would be refused as unknown).
  const std::string config = simConfigWith("  motors:\n", "", "nomotors", "\ntorque_loop:");
  const auto [rc, log] = runDaemon(config);
  EXPECT_EQ(rc, 2) << log;
  EXPECT_NE(log.find(config + ": arm.motors: required"), std::string::npos) << log;
  EXPECT_EQ(log.find("ready"), std::string::npos) << "must never report ready\n" << log;
  fs::remove_all(fs::path(config).parent_path());
}

TEST(CosmikdStartup, InvertedJointLimitsInTheRobotExitTwoNamingTheJoint) {
  // A copy of the shipped panda (robot YAML + URDF; it has no meshes) with panda_joint4's lower
  // and upper limits swapped, named by path in `robot:`.
  const fs::path dir = fs::temp_directory_path() / ("cosmikd_startup_robot_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string robots = std::string(COSMIK_SOURCE_DIR) + "/planner/robots/panda/";
  fs::copy_file(robots + "panda.yaml", dir / "panda.yaml", fs::copy_options::overwrite_existing);
  std::ifstream in(robots + "panda.urdf");
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const std::string limits = R"(<limit lower="-3.0718" upper="-0.0698")";
  const auto pos = urdf.find(limits);
  ASSERT_NE(pos, std::string::npos);
  urdf.replace(pos, limits.size(), R"(<limit lower="-0.0698" upper="-3.0718")");
  std::ofstream(dir / "panda.urdf") << urdf;

  const std::string config = simConfigWith("robot: panda", "robot: " + (dir / "panda.yaml").string(), "inverted");
  const auto [rc, log] = runDaemon(config);
  EXPECT_EQ(rc, 2) << log;
  EXPECT_NE(log.find("configuration refused: " + config + ": robot: "), std::string::npos) << log;
  EXPECT_NE(log.find("joint 'panda_joint4' limit: lower must be < upper"), std::string::npos) << log;
  EXPECT_EQ(log.find("ready"), std::string::npos) << "must never report ready\n" << log;
  fs::remove_all(fs::path(config).parent_path());
  fs::remove_all(dir);
}

TEST(CosmikdStartup, ABusThatDoesNotExistExitsOneNamingIt) {
  const std::string config = simConfigWith("loopback:cosmik-arm:0/2", "socketcan:nosuchcan0", "nobus");
  const auto [rc, log] = runDaemon(config);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("nosuchcan0"), std::string::npos) << log;
  EXPECT_NE(log.find("start-up failed"), std::string::npos) << log;
  fs::remove_all(fs::path(config).parent_path());
}

TEST(CosmikdStartup, AnOperatorKeyOthersCanReadExitsOneBeforeTheMotorsNamingIt) {
  const std::string config = simConfigWith("loopback:cosmik-arm:0/2", "socketcan:nosuchcan0", "openkey");
  const std::string key = (fs::path(config).parent_path() / "operator.key").string();
  fs::permissions(key, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read);
  const auto [rc, log] = runDaemon(config);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("operator key " + key + ": mode 0644 lets other users read or change it"), std::string::npos) << log;
  EXPECT_EQ(log.find("nosuchcan0"), std::string::npos) << "the key is checked before any bus is opened\n" << log;
  fs::remove(key);
  const auto [rc_missing, log_missing] = runDaemon(config);
  EXPECT_EQ(rc_missing, 1) << log_missing;
  EXPECT_NE(log_missing.find("operator key " + key + ": No such file or directory"), std::string::npos) << log_missing;
  fs::remove_all(fs::path(config).parent_path());
}

TEST(CosmikdStartup, SilentMotorsFailTheEnableNamingThemAndExitOne) {
  COSMIK_RUN_IN_PRIVATE_NETNS();
  // The bus exists (loopback) but no simulated arm answers on it.
  const std::string config = simConfigWith("loopback:cosmik-arm:0/2", "loopback:cosmik-nobody:0/2", "silent");
  const auto [rc, log] = runDaemon(config);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("no reply from panda_joint1"), std::string::npos) << log;
  EXPECT_NE(log.find("panda_joint7"), std::string::npos) << log;
  EXPECT_EQ(log.find("ready"), std::string::npos) << "must never report ready\n" << log;
  fs::remove_all(fs::path(config).parent_path());
}

}  // namespace
}  // namespace cosmik::test
