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

namespace cosmik::test {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

std::string simConfigWith(const std::string& from, const std::string& to, const std::string& name) {
  std::ifstream in(std::string(COSMIK_SOURCE_DIR) + "/daemon/cosmikd_sim.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) s.replace(pos, from.size(), to);
  const fs::path p = fs::temp_directory_path() / ("cosmikd_startup_" + name + "_" + std::to_string(::getpid()) + ".yaml");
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
  fs::remove(config);
}

TEST(CosmikdStartup, ABusThatDoesNotExistExitsOneNamingIt) {
  const std::string config = simConfigWith("loopback:cosmik-arm:0/2", "socketcan:nosuchcan0", "nobus");
  const auto [rc, log] = runDaemon(config);
  EXPECT_EQ(rc, 1) << log;
  EXPECT_NE(log.find("nosuchcan0"), std::string::npos) << log;
  EXPECT_NE(log.find("start-up failed"), std::string::npos) << log;
  fs::remove(config);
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
  fs::remove(config);
}

}  // namespace
}  // namespace cosmik::test
