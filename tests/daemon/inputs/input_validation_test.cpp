// Every LCM input of cosmikd is checked before it can reach the planner: each bad field is
// refused with a reason naming it, and a refused message leaves the last good value untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "daemon/config/daemon_config.hpp"
#include "daemon/inputs/input_validation.hpp"
#include "lcmtypes/wire_check.hpp"
#include "planner/model/robot_description.hpp"

namespace cosmik::daemon {
namespace {

constexpr std::int64_t kNowWallUs = 1'800'000'000'000'000;  // some instant in 2027
constexpr ReceiveTime kNow{5'000'000'000, kNowWallUs};
const double kNaN = std::numeric_limits<double>::quiet_NaN();

human_capsules_t forearm() {
  human_capsules_t m;
  m.utime = kNowWallUs - 40'000;  // captured 40 ms ago
  m.source = "test";
  m.sequence = 7;
  m.frame_id = "world";
  m.n_capsules = 1;
  m.p_a_m = {{0.4, 0.0, 0.3}};
  m.p_b_m = {{0.7, 0.0, 0.3}};
  m.radius_m = {0.05};
  m.body_part = {human_capsules_t::PART_FOREARM_LEFT};
  m.n_position_std = 0;
  return m;
}

std::string check(const human_capsules_t& m, HumanFrame& out) { return checkHumanCapsules(m, HumanInputConfig{}, kNow, out); }

TEST(HumanCapsulesInput, AValidFrameIsCopiedWithItsCaptureTimeOnOurClock) {
  HumanFrame out;
  ASSERT_EQ(check(forearm(), out), "");
  EXPECT_EQ(out.n, 1);
  EXPECT_EQ(out.sequence, 7u);
  EXPECT_DOUBLE_EQ(out.capsules[0].p_b_m[0], 0.7);
  EXPECT_DOUBLE_EQ(out.capsules[0].radius_m, 0.05);
  EXPECT_EQ(out.receive_ns, kNow.monotonic_ns);
  EXPECT_EQ(out.capture_ns, kNow.monotonic_ns - 40'000'000);  // 40 ms of transport latency
}

TEST(HumanCapsulesInput, PositionUncertaintyInflatesTheRadius) {
  human_capsules_t m = forearm();
  m.n_position_std = 1;
  m.position_std_m = {0.01};
  HumanFrame out;
  ASSERT_EQ(check(m, out), "");
  EXPECT_DOUBLE_EQ(out.capsules[0].radius_m, 0.05 + 3.0 * 0.01);  // human.uncertainty.sigmas' default
  EXPECT_DOUBLE_EQ(out.capsules[0].position_std_m, 0.01);
  // The inflation is the torque loop's also when the planner samples the person instead.
  HumanInputConfig sampling;
  sampling.uncertainty.mode = HumanUncertaintyMode::kSample;
  sampling.uncertainty.sigmas = 2.0;
  ASSERT_EQ(checkHumanCapsules(m, sampling, kNow, out), "");
  EXPECT_DOUBLE_EQ(out.capsules[0].radius_m, 0.05 + 2.0 * 0.01);
}

TEST(HumanCapsulesInput, EachBadFieldIsRefusedAndTheLastGoodFrameKept) {
  struct Case {
    const char* what;
    void (*edit)(human_capsules_t&);
    const char* reason;
  };
  const Case cases[] = {
      {"NaN endpoint", [](human_capsules_t& m) { m.p_a_m[0][1] = kNaN; }, "capsules[0]: endpoint not finite"},
      {"inf endpoint", [](human_capsules_t& m) { m.p_b_m[0][2] = std::numeric_limits<double>::infinity(); }, "capsules[0]: endpoint not finite"},
      {"negative radius", [](human_capsules_t& m) { m.radius_m[0] = -0.1; }, "capsules[0]: radius must be > 0"},
      {"NaN radius", [](human_capsules_t& m) { m.radius_m[0] = kNaN; }, "capsules[0]: radius must be > 0"},
      {"huge radius", [](human_capsules_t& m) { m.radius_m[0] = 3.0; }, "capsules[0]: radius above"},
      {"far away", [](human_capsules_t& m) { m.p_a_m[0][0] = 40.0; }, "capsules[0]: endpoint outside the human box"},
      {"other frame", [](human_capsules_t& m) { m.frame_id = "camera"; }, "frame_id: 'camera'"},
      {"std count", [](human_capsules_t& m) { m.n_position_std = 1; m.position_std_m = {kNaN}; }, "position_std_m[0]"},
      {"future", [](human_capsules_t& m) { m.utime = kNowWallUs + 5'000'000; }, "utime: 5000 ms in the future"},
      {"distant past", [](human_capsules_t& m) { m.utime = kNowWallUs - 3'600'000'000LL; }, "stale on arrival"},
      // The age and lead are computed without overflow for any int64 on the wire.
      {"earliest utime", [](human_capsules_t& m) { m.utime = std::numeric_limits<std::int64_t>::min(); }, "stale on arrival"},
      {"latest utime", [](human_capsules_t& m) { m.utime = std::numeric_limits<std::int64_t>::max(); }, "in the future"},
  };
  HumanFrame out;
  ASSERT_EQ(check(forearm(), out), "");
  for (const Case& c : cases) {
    human_capsules_t m = forearm();
    c.edit(m);
    const HumanFrame before = out;
    const std::string reason = check(m, out);
    EXPECT_NE(reason.find(c.reason), std::string::npos) << c.what << ": " << reason;
    EXPECT_EQ(std::memcmp(&before, &out, sizeof out), 0) << c.what << " changed the last good frame";
  }
}

TEST(CaptureTime, LiesBetweenBootAndArrivalForAnyTimestamp) {
  EXPECT_EQ(captureMonotonicNs(kNowWallUs - 40'000, kNow), kNow.monotonic_ns - 40'000'000);
  EXPECT_EQ(captureMonotonicNs(kNowWallUs + 40'000, kNow), kNow.monotonic_ns);  // never after arrival
  EXPECT_EQ(captureMonotonicNs(std::numeric_limits<std::int64_t>::max(), kNow), kNow.monotonic_ns);
  EXPECT_EQ(captureMonotonicNs(std::numeric_limits<std::int64_t>::min(), kNow), 0);  // never before boot
}

TEST(HumanCapsulesInput, TenThousandCapsulesNeverGetPastTheWireCheck) {
  human_capsules_t m = forearm();
  m.n_capsules = 10'000;
  m.p_a_m.assign(10'000, std::vector<double>{0.4, 0.0, 0.3});
  m.p_b_m.assign(10'000, std::vector<double>{0.7, 0.0, 0.3});
  m.radius_m.assign(10'000, 0.05);
  m.body_part.assign(10'000, 0);
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  ASSERT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  human_capsules_t decoded;
  const lcmtypes::WireCheck w = lcmtypes::decodeChecked(buf.data(), static_cast<int>(buf.size()), decoded);
  EXPECT_FALSE(w.ok);
  EXPECT_STREQ(w.reason, "array count negative or above its MAX");
}

scene_t tableScene() {
  scene_t s;
  s.utime = kNowWallUs;
  s.sequence = 1;
  s.frame_id = "world";
  s.n_capsules = 1;
  s.capsule_p_a_m = {{0.5, 0.0, 0.0}};
  s.capsule_p_b_m = {{0.5, 0.0, 0.3}};
  s.capsule_radius_m = {0.04};
  s.n_spheres = 1;
  s.sphere_center_m = {{0.3, 0.3, 0.3}};
  s.sphere_radius_m = {0.1};
  s.n_boxes = 1;
  s.box_center_m = {{0.6, 0.0, 0.1}};
  s.box_quat_wxyz = {{0.0, 0.0, 0.0, 2.0}};  // not a rotation
  s.box_half_extents_m = {{0.1, 0.2, 0.05}};
  return s;
}

TEST(SceneInput, ChecksEveryShapeAndItsOrientation) {
  SceneFrame out;
  scene_t s = tableScene();
  EXPECT_NE(checkScene(s, HumanInputConfig{}, kNow, out).find("boxes[0].quat_wxyz: not a unit quaternion"), std::string::npos);
  s.box_quat_wxyz = {{0.0, 0.0, 0.0, 1.0}};
  ASSERT_EQ(checkScene(s, HumanInputConfig{}, kNow, out), "");
  EXPECT_EQ(out.n_capsules, 1);
  EXPECT_EQ(out.n_spheres, 1);
  EXPECT_EQ(out.n_boxes, 1);
  EXPECT_DOUBLE_EQ(out.boxes[0].quat_wxyz[3], 1.0);
  s.box_half_extents_m[0][1] = 0.0;
  EXPECT_NE(checkScene(s, HumanInputConfig{}, kNow, out).find("boxes[0]: half extents"), std::string::npos);
  s = tableScene();
  s.box_quat_wxyz = {{1.0, 0.0, 0.0, 0.0}};
  s.sphere_radius_m[0] = -1.0;
  EXPECT_NE(checkScene(s, HumanInputConfig{}, kNow, out).find("spheres[0]: radius must be > 0"), std::string::npos);
}

class GoalInput : public ::testing::Test {
 protected:
  static goal_t poseGoal() {
    goal_t g;
    g.utime = kNowWallUs;
    g.goal_id = 3;
    g.type = goal_t::TYPE_EE_POSE;
    g.frame_id = "world";
    g.p_frame_ee_m[0] = 0.45;
    g.p_frame_ee_m[1] = -0.35;
    g.p_frame_ee_m[2] = 0.25;
    g.quat_frame_ee_wxyz[0] = 0.0;
    g.quat_frame_ee_wxyz[1] = 1.0;
    g.quat_frame_ee_wxyz[2] = 0.0;
    g.quat_frame_ee_wxyz[3] = 0.0;
    g.position_tolerance_m = 0.02;
    g.orientation_tolerance_rad = 0.1;
    g.n_joints = 0;
    g.joint_tolerance_rad = 0.0;
    return g;
  }
  std::string check(const goal_t& g, GoalFrame& out) { return checkGoal(g, robot_, GoalPolicy{}, kNow, out); }
  model::RobotDescription robot_ = model::loadRobotDescription(model::defaultRobotYaml());
};

TEST_F(GoalInput, PoseGoalsInsideTheBoxAreAccepted) {
  GoalFrame out;
  ASSERT_EQ(check(poseGoal(), out), "");
  EXPECT_EQ(out.goal_id, 3);
  EXPECT_FALSE(out.joint_goal);
  EXPECT_DOUBLE_EQ(out.p_world_tcp_m[1], -0.35);
}

TEST_F(GoalInput, BadPoseGoalsAreRefusedByField) {
  GoalFrame out;
  goal_t g = poseGoal();
  g.p_frame_ee_m[0] = 1.5;
  EXPECT_NE(check(g, out).find("p_frame_ee_m: outside the goal box"), std::string::npos);
  g = poseGoal();
  g.p_frame_ee_m[2] = kNaN;
  EXPECT_NE(check(g, out).find("p_frame_ee_m: not finite"), std::string::npos);
  g = poseGoal();
  g.quat_frame_ee_wxyz[0] = 0.5;
  EXPECT_NE(check(g, out).find("quat_frame_ee_wxyz: not a unit quaternion"), std::string::npos);
  g = poseGoal();
  g.position_tolerance_m = 0.5;
  EXPECT_NE(check(g, out).find("position_tolerance_m"), std::string::npos);
  g = poseGoal();
  g.frame_id = "tool";
  EXPECT_NE(check(g, out).find("frame_id"), std::string::npos);
  g = poseGoal();
  g.type = 9;
  EXPECT_NE(check(g, out).find("type: 9"), std::string::npos);
  EXPECT_EQ(out.goal_id, -1) << "a refused goal must not be written";
}

TEST_F(GoalInput, JointGoalsMustFitTheRobot) {
  goal_t g = poseGoal();
  g.type = goal_t::TYPE_JOINT;
  g.n_joints = 7;
  g.q_rad = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
  g.joint_tolerance_rad = 0.02;
  GoalFrame out;
  ASSERT_EQ(check(g, out), "");
  EXPECT_TRUE(out.joint_goal);
  g.q_rad[3] = 0.5;  // joint 4 of the Panda only goes to -0.07 rad
  EXPECT_NE(check(g, out).find("q_rad[3]: not finite or outside the joint limits"), std::string::npos);
  g.n_joints = 6;
  g.q_rad.resize(6);
  EXPECT_NE(check(g, out).find("n_joints: 6, the robot has 7"), std::string::npos);
}

TEST(CommandInput, CommandsThatMoveTheArmNeedTheConfigsPermission) {
  command_t c;
  c.command = command_t::COMMAND_STOP;
  EXPECT_EQ(checkCommand(c, false), "");
  c.command = command_t::COMMAND_DISABLE;
  EXPECT_EQ(checkCommand(c, false), "");
  c.command = command_t::COMMAND_ENABLE;
  EXPECT_NE(checkCommand(c, false).find("refused"), std::string::npos);
  EXPECT_EQ(checkCommand(c, true), "");
  c.command = command_t::COMMAND_RESUME;
  EXPECT_NE(checkCommand(c, false).find("refused"), std::string::npos);
  c.command = 42;
  EXPECT_NE(checkCommand(c, true).find("command: 42"), std::string::npos);
}

}  // namespace
}  // namespace cosmik::daemon
