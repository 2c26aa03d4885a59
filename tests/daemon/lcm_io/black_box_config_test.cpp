// `safety: black_box:` of the daemon's config: the shipped values, a relative directory beside
// the file, and every bad value refused naming its key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "daemon/config/daemon_config.hpp"
#include "tests/daemon/lcm_io/black_box_samples.hpp"

namespace cosmik::test::black_box {
namespace {

namespace fs = std::filesystem;
using daemon::DaemonConfig;
using daemon::loadDaemonConfig;

std::string source(const std::string& rel) { return std::string(COSMIK_SOURCE_DIR) + "/" + rel; }

constexpr const char* kSimBlackBox = "  black_box:\n    directory: black_box";

/// daemon/cosmikd_sim.yaml with its black_box section replaced by `section`, written into `dir`.
std::string simWith(const fs::path& dir, const std::string& section) {
  std::ifstream in(source("daemon/cosmikd_sim.yaml"));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto at = text.find(kSimBlackBox);
  EXPECT_NE(at, std::string::npos) << "daemon/cosmikd_sim.yaml has no '" << kSimBlackBox << "'";
  if (at != std::string::npos) text.replace(at, std::strlen(kSimBlackBox), section);
  const fs::path p = dir / "cosmikd.yaml";
  std::ofstream(p) << text;
  return p.string();
}

TEST(BlackBoxConfig, ShippedFilesWriteToTheStateDirectoryAndBesideTheSimConfig) {
  const DaemonConfig prod = loadDaemonConfig(source("systemd/cosmikd.yaml"));
  EXPECT_TRUE(prod.black_box.enabled);
  EXPECT_EQ(prod.black_box.directory, "/var/lib/cosmik/black_box");
  EXPECT_EQ(prod.black_box.history, std::chrono::milliseconds(2000));
  EXPECT_EQ(prod.black_box.tail, std::chrono::milliseconds(500));
  EXPECT_EQ(prod.black_box.max_files, 20);
  const DaemonConfig sim = loadDaemonConfig(source("daemon/cosmikd_sim.yaml"));
  EXPECT_TRUE(sim.black_box.enabled);
  EXPECT_EQ(sim.black_box.directory, fs::path(source("daemon/black_box")).lexically_normal().string());
}

TEST(BlackBoxConfig, KeysAreReadAsWritten) {
  ScratchDir scratch(kScratchPrefix);
  const DaemonConfig c = loadDaemonConfig(simWith(
      scratch.path(), "  black_box:\n    enabled: false\n    directory: logs/bb\n    history_ms: 1500\n    tail_ms: 0\n    max_files: 3"));
  EXPECT_FALSE(c.black_box.enabled);
  EXPECT_EQ(c.black_box.directory, (scratch.path() / "logs" / "bb").string());
  EXPECT_EQ(c.black_box.history, std::chrono::milliseconds(1500));
  EXPECT_EQ(c.black_box.tail, std::chrono::milliseconds(0));
  EXPECT_EQ(c.black_box.max_files, 3);
  const DaemonConfig absolute = loadDaemonConfig(simWith(scratch.path(), "  black_box:\n    directory: /srv/black_box"));
  EXPECT_EQ(absolute.black_box.directory, "/srv/black_box");
}

TEST(BlackBoxConfig, EveryMistakeNamesItsKey) {
  ScratchDir scratch(kScratchPrefix);
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"    directory: \"\"", "safety.black_box.directory: must not be empty"},
      {"    history_ms: 0", "safety.black_box.history_ms: "},
      {"    history_ms: 0.4", "safety.black_box.history_ms: must cover at least one torque-loop cycle"},
      {"    tail_ms: -1", "safety.black_box.tail_ms: "},
      {"    history_ms: 9000\n    tail_ms: 1500", "safety.black_box.history_ms: history_ms \\+ tail_ms must be at most 10000"},
      {"    max_files: 0", "safety.black_box.max_files: must be >= 1"},
      {"    enabled: sometimes", "safety.black_box.enabled: expected true or false"},
      {"    history_s: 2", "safety.black_box.history_s: unknown key"},
  };
  for (const auto& [value, expected] : cases) {
    const std::string path = simWith(scratch.path(), "  black_box:\n" + value);
    try {
      static_cast<void>(loadDaemonConfig(path));
      ADD_FAILURE() << value << ": accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(std::regex_search(e.what(), std::regex(expected))) << value << ": " << e.what();
    }
  }
}

}  // namespace
}  // namespace cosmik::test::black_box
