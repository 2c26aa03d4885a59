// The last-known-pose file: what is written reads back, a missing file is no expectation, and a
// file that is malformed or another robot's is refused naming the file and the reason.
#include "daemon/supervisor/last_pose.hpp"

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace cosmik::daemon {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPanda{"panda_joint1", "panda_joint2", "panda_joint3", "panda_joint4",
                                      "panda_joint5", "panda_joint6", "panda_joint7"};
constexpr std::array<double, 7> kReady{0.0, -0.785398163, 0.0, -2.356194490, 0.0, 1.570796327, 0.785398163};

class LastPose : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("last_pose_test_" + std::to_string(::getpid()));
  std::string file = (dir / "last_pose.yaml").string();

  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  void writeText(const std::string& text) const { std::ofstream(file) << text; }
  std::string errorOf() const {
    try {
      static_cast<void>(readLastPose(file, kPanda));
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(LastPose, WhatIsWrittenReadsBack) {
  writeLastPose(file, kPanda, kReady);
  const std::optional<JointPose> pose = readLastPose(file, kPanda);
  ASSERT_TRUE(pose);
  for (std::size_t j = 0; j < kReady.size(); ++j) EXPECT_NEAR((*pose)[j], kReady[j], 1e-9) << j;
  EXPECT_FALSE(fs::exists(file + ".partial"));
  // Written again over the old one.
  std::array<double, 7> moved = kReady;
  moved[3] += 0.5;
  writeLastPose(file, kPanda, moved);
  EXPECT_NEAR((*readLastPose(file, kPanda))[3], moved[3], 1e-9);
}

TEST_F(LastPose, AMissingFileIsNoExpectation) { EXPECT_FALSE(readLastPose(file, kPanda)); }

TEST_F(LastPose, AFileOfAnotherRobotIsRefusedNamingBothJointLists) {
  const std::vector<std::string> other{"shoulder", "elbow", "wrist"};
  writeLastPose(file, other, std::array<double, 3>{0.1, 0.2, 0.3});
  const std::string e = errorOf();
  EXPECT_NE(e.find(file), std::string::npos) << e;
  EXPECT_NE(e.find("the joints [shoulder, elbow, wrist] are not this robot's [panda_joint1, "), std::string::npos) << e;
  // The same joints in another order are another arm configuration too.
  std::vector<std::string> swapped = kPanda;
  std::swap(swapped[0], swapped[1]);
  writeLastPose(file, swapped, kReady);
  EXPECT_NE(errorOf().find("are not this robot's"), std::string::npos);
}

TEST_F(LastPose, MalformedFilesAreRefusedNamingTheKey) {
  writeText("");
  EXPECT_NE(errorOf().find("q_rad: required"), std::string::npos) << errorOf();
  writeText("q_rad: [0, 1, 2, 3, 4, 5, 6]\n");
  EXPECT_NE(errorOf().find("q_rad"), std::string::npos) << errorOf();
  writeText("pose: {}\nq_rad: {}\n");
  EXPECT_NE(errorOf().find("pose"), std::string::npos) << errorOf();
  std::string text = "q_rad:\n";
  for (const std::string& j : kPanda) text += "  " + j + ": " + (j == "panda_joint4" ? "elbow" : "0.1") + "\n";
  writeText(text);
  EXPECT_NE(errorOf().find("q_rad.panda_joint4: expected a number, got 'elbow'"), std::string::npos) << errorOf();
  writeText("q_rad: {panda_joint1: [unclosed\n");
  EXPECT_NE(errorOf().find("not valid YAML"), std::string::npos) << errorOf();
}

TEST_F(LastPose, AFailedWriteLeavesThePreviousFileAndNoPartialOne) {
  writeLastPose(file, kPanda, kReady);
  // A directory where the file should go: the rename fails.
  const std::string blocked = (dir / "blocked").string();
  fs::create_directories(fs::path(blocked) / "inside");
  try {
    writeLastPose(blocked, kPanda, kReady);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write the last known pose (rename)"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(blocked + ".partial"));
  EXPECT_THROW(writeLastPose((dir / "no" / "such" / "dir.yaml").string(), kPanda, kReady), std::runtime_error);
  EXPECT_TRUE(readLastPose(file, kPanda));
  EXPECT_THROW(writeLastPose(file, kPanda, std::array<double, 2>{0.0, 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace cosmik::daemon
