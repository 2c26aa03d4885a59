// cosmik-cli check-robot on the shipped OpenArm, and the descriptions it must refuse: a wrong
// motor range, a joint limit beyond its motor's range, an uncovered link, gains the motors would
// clamp, a listed self-pair in contact at the zero pose; each names the field.
#include "tools/cli/check_robot.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace cosmik::cli {
namespace {

const std::string kSource = COSMIK_SOURCE_DIR;
const std::string kRobotDir = kSource + "/planner/robots/openarm";
const std::string kArm = kSource + "/drivers/arm/openarm.yaml";

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// `text` with `from` replaced by `to` (which must be there).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Outcome {
  int code = -1;
  std::string out, err;
};

Outcome run(const CheckRobotArgs& args) {
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  Outcome o;
  o.code = checkRobot(args, out, err);
  for (auto [f, s] : {std::pair{out, &o.out}, std::pair{err, &o.err}}) {
    std::rewind(f);
    char buf[4096];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s->append(buf, n);
    std::fclose(f);
  }
  return o;
}

class CheckRobotTest : public ::testing::Test {
 protected:
  std::string dir = ::testing::TempDir() + "check_robot_" + std::to_string(::getpid());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }

  /// openarm.yaml with one replacement, its files made absolute (a changed URDF when given).
  std::string robotYaml(const std::string& from, const std::string& to, const std::string& urdf = "") {
    std::string text = readText(kRobotDir + "/openarm.yaml");
    if (!from.empty()) text = replaced(text, from, to);
    text = replaced(text, "urdf: openarm.urdf", "urdf: " + (urdf.empty() ? kRobotDir + "/openarm.urdf" : urdf));
    text = replaced(text, "collision_hulls: openarm_hulls.yaml", "collision_hulls: " + kRobotDir + "/openarm_hulls.yaml");
    const std::string path = dir + "/robot.yaml";
    std::ofstream(path) << text;
    return path;
  }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
  }
  static void expectRefused(const Outcome& o, const std::string& field) {
    EXPECT_EQ(o.code, 1) << o.out;
    EXPECT_NE(o.err.find("check-robot: refused: "), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(field), std::string::npos) << "wanted '" << field << "' in: " << o.err;
  }
};

TEST_F(CheckRobotTest, ShippedOpenArmPassesEveryCheck) {
  const Outcome o = run({"openarm", kArm});
  std::printf("%s%s", o.out.c_str(), o.err.c_str());
  EXPECT_EQ(o.code, 0) << o.err;
  for (const char* part : {"capsule coverage of the collision meshes", "openarm_link4", "self-pairs at the zero pose",
                           "listed pairs in contact: none", "joint limits against the motors", "OK\n"})
    EXPECT_NE(o.out.find(part), std::string::npos) << part;
}

TEST_F(CheckRobotTest, TheShippedPandaPassesWithoutMeshes) {
  const Outcome o = run({"panda", ""});
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("capsule coverage: not checked"), std::string::npos) << o.out;
}

TEST_F(CheckRobotTest, AWrongMotorRangeIsRefused) {
  const std::string arm = write("arm.yaml", replaced(readText(kArm), "reply_id: 0x13, model: DM4340}",
                                                      "reply_id: 0x13, ranges: {p_max_rad: 12.5, v_max_rad_s: 10, t_max_nm: -28}}"));
  expectRefused(run({robotYaml("", ""), arm}), "arm.motors[2].ranges");
}

TEST_F(CheckRobotTest, AMotorTooWeakForItsJointIsRefused) {
  const std::string arm = write("arm.yaml", replaced(readText(kArm), "reply_id: 0x11, model: DM8009}", "reply_id: 0x11, model: DM4310}"));
  expectRefused(run({robotYaml("", ""), arm}), "arm.motors[0].ranges.t_max_nm: joint 1 (openarm_joint1): effort limit 40");
}

TEST_F(CheckRobotTest, AJointLimitBeyondItsMotorsRangeIsRefused) {
  // Joint 4's range opened to 13 rad: past the DM4340's +-12.5 rad position field.
  const std::string urdf = write("openarm.urdf", replaced(readText(kRobotDir + "/openarm.urdf"),
                                                         "lower=\"0.0\" upper=\"2.443461\"", "lower=\"0.0\" upper=\"13.0\""));
  expectRefused(run({robotYaml("", "", urdf), kArm}), "arm.motors[3].ranges.p_max_rad: joint 4 (openarm_joint4)");
}

TEST_F(CheckRobotTest, AnUncoveredLinkIsRefused) {
  const std::string text = readText(kRobotDir + "/openarm.yaml");
  const auto at = text.find("{name: link4,");
  ASSERT_NE(at, std::string::npos);
  const auto r = text.find("radius: ", at);
  const auto end = text.find('}', r);
  const std::string capsule = text.substr(at, end - at + 1);
  const std::string thin = capsule.substr(0, r - at) + "radius: 0.01}";
  expectRefused(run({robotYaml(capsule, thin), kArm}), "capsules: link 'openarm_link4' is not covered");
}

TEST_F(CheckRobotTest, GainsTheMotorsWouldClampAreRefusedWithThePdOnTheMotors) {
  const std::string yaml = robotYaml("kd_Nms_rad: [5, 5,", "kd_Nms_rad: [6, 5,");
  expectRefused(run({yaml, kArm, 1e-3, true}), "follower_gains.kd_Nms_rad[0]: 1.000000 beyond the motor's MIT kd range");
  // With the PD on the host the gain never reaches the motor: reported, not refused.
  const Outcome host = run({yaml, kArm});
  EXPECT_EQ(host.code, 0) << host.err;
  EXPECT_NE(host.out.find("the PD must run on the host"), std::string::npos) << host.out;
}

TEST_F(CheckRobotTest, AListedPairInContactAtTheZeroPoseIsRefused) {
  // link1 and link3 sit end to end along the upright arm: fattened, they overlap at q = 0.
  const std::string text = readText(kRobotDir + "/openarm.yaml");
  const auto at = text.find("{name: link3,");
  ASSERT_NE(at, std::string::npos);
  const auto r = text.find("radius: ", at);
  const std::string capsule = text.substr(at, text.find('}', r) - at + 1);
  const std::string fat = capsule.substr(0, r - at) + "radius: 0.2}";
  const std::string path = robotYaml(capsule, fat);
  std::string yaml = readText(path);
  yaml = replaced(yaml, "self_collision_pairs:\n", "self_collision_pairs:\n  - [link1, link3]\n");
  std::ofstream(path) << yaml;
  expectRefused(run({path, ""}), "self_collision_pairs[0]: capsules link1/link3 overlap by");
}

TEST_F(CheckRobotTest, AListedPairWithinItsMarginAtTheReadyPoseIsRefused) {
  // The upper arm and the forearm lie 39 mm apart at the ready pose: beyond OpenArm's 25 mm self
  // margin, within the people's 50 mm that applies when the robot gives none.
  const std::string path = robotYaml("self_collision_margin_m: 0.025\n", "");
  expectRefused(run({path, ""}), "capsules link3/link5 are 39.");
  expectRefused(run({path, ""}), "mm apart at the ready pose, within the self pairs' margin of 50.0");
}

TEST_F(CheckRobotTest, AnUnknownRobotIsRefused) {
  expectRefused(run({"no_such_arm", ""}), "robot 'no_such_arm': neither a file nor a shipped robot");
}

}  // namespace
}  // namespace cosmik::cli
