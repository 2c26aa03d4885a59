// lcm-spy decodes a black-box file: BlackBoxSpyDecode.java looks every event's type up as lcm-spy
// does (lcm.spy.LCMTypeDatabase over lcm.jar and the generated cosmik_lcmtypes.jar, the class
// path tools/cosmik-spy gives lcm.spy.Spy) and decodes it. Skipped, and said so, only where Java
// or one of the jars is missing (tools/setup-deps installs them).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>

#include "cosmik/robot_state_t.hpp"
#include "cosmik/status_t.hpp"
#include "tests/daemon/lcm_io/black_box_samples.hpp"
#include "tests/support/child_process.hpp"

namespace cosmik::test::black_box {
namespace {

namespace fs = std::filesystem;

/// What is missing to run lcm-spy's decoding, "" when nothing.
std::string missingJava() {
  if (std::string(COSMIK_JAVA).empty() || access(COSMIK_JAVA, X_OK) != 0)
    return "no Java runtime found at configure time (Debian: default-jdk-headless)";
  if (!fs::exists(COSMIK_LCM_JAVA_JAR)) return std::string(COSMIK_LCM_JAVA_JAR) + " is missing (Debian: liblcm-java)";
  if (std::string(COSMIK_LCMTYPES_JAR).empty())
    return "cosmik_lcmtypes.jar is not built: no JDK or no lcm.jar at configure time (lcmtypes/CMakeLists.txt)";
  if (!fs::exists(COSMIK_LCMTYPES_JAR)) return std::string(COSMIK_LCMTYPES_JAR) + " is missing (target cosmik_lcmtypes_jar)";
  return "";
}

std::map<std::string, std::string> keyValues(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (const auto eq = line.find('='); eq != std::string::npos) out[line.substr(0, eq)] = line.substr(eq + 1);
  return out;
}

TEST(BlackBoxSpy, LcmSpyDecodesEveryCycleAsBlackBoxCycle) {
  if (const std::string missing = missingJava(); !missing.empty()) {
    std::fprintf(stderr, "\n*** SKIPPED BlackBoxSpy: %s ***\n\n", missing.c_str());
    GTEST_SKIP() << missing;
  }
  ScratchDir scratch(kScratchPrefix);
  const std::string path = writeFaultLog(scratch.path());
  ASSERT_FALSE(path.empty());
  const std::vector<LoggedCycle> logged = readLog(path);
  ASSERT_EQ(logged.size(), 2501u);

  // Source-file mode (Java 11+): compiled in memory against the same class path it runs with.
  std::string class_path = std::string(COSMIK_LCM_JAVA_JAR) + ":" + COSMIK_LCMTYPES_JAR;
  // lcm-spy's chart classes need it; without, the type scan only complains about them.
  if (const char* chart = "/usr/share/java/jchart2d.jar"; fs::exists(chart)) class_path += std::string(":") + chart;
  ChildProcess java({COSMIK_JAVA, "-Djava.awt.headless=true", "-cp", class_path,
                     std::string(COSMIK_SOURCE_DIR) + "/tests/daemon/lcm_io/BlackBoxSpyDecode.java", path},
                    (scratch.path() / "java.out").string(), (scratch.path() / "java.err").string());
  const std::optional<int> rc = java.waitFor(std::chrono::seconds(300));  // liveness only
  ASSERT_TRUE(rc.has_value()) << "java did not finish";
  ASSERT_EQ(*rc, 0) << java.log() << java.stderrLog();

  const std::map<std::string, std::string> out = keyValues(java.log());
  const auto get = [&](const char* key) { return out.contains(key) ? out.at(key) : std::string("<missing>"); };
  EXPECT_EQ(get("events"), std::to_string(logged.size())) << java.log();
  EXPECT_EQ(get("decoded"), std::to_string(logged.size()));
  EXPECT_EQ(get("channels"), "COSMIK_BLACK_BOX");
  EXPECT_EQ(get("type"), "cosmik.black_box_cycle_t");
  EXPECT_EQ(get("time_mismatches"), "0") << "each event's time is its cycle's utime";
  EXPECT_EQ(get("first_cycle"), std::to_string(logged.front().cycle.cycle));
  EXPECT_EQ(get("last_cycle"), std::to_string(logged.back().cycle.cycle));
  EXPECT_EQ(get("first_n_joints"), std::to_string(kDof));
  EXPECT_EQ(std::strtod(get("first_q_rad_3").c_str(), nullptr), logged.front().cycle.q_rad[3]);
  EXPECT_EQ(get("last_fault_flags"), std::to_string(+status_t::FAULT_ENCODER_JUMP));
  EXPECT_EQ(std::strtod(get("last_separation_m").c_str(), nullptr), logged.back().cycle.separation_m);
}

}  // namespace
}  // namespace cosmik::test::black_box
