#include "planner/model/robot_description.hpp"

#include <cstdlib>
#include <filesystem>
#include <unistd.h>

#include <gtest/gtest.h>

#include "planner/model/kinematics.hpp"
#include "test_support.hpp"

namespace cosmik::model {
namespace {

/// Closest distance between segments [p0, p1] and [q0, q1] (Ericson, Real-Time Collision
/// Detection 5.1.9), written here so the test does not depend on planner/geometry.
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-15;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) return r.norm();
  if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > eps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

TEST(SegmentDistanceTest, KnownCases) {
  using V = Eigen::Vector3d;
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(1, 0, 0), V(0, 1, 0), V(1, 1, 0)), 1.0, 1e-15);
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(1, 0, 0), V(0.5, -1, 1), V(0.5, 1, 1)), 1.0, 1e-15);
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(1, 0, 0), V(2, 0, 0), V(3, 0, 0)), 1.0, 1e-15);
  EXPECT_NEAR(segmentDistance(V(0, 0, 0), V(0, 0, 0), V(-1, 1, 0), V(1, 1, 0)), 1.0, 1e-15);
}

TEST(RobotDescriptionTest, PandaYaml) {
  const RobotDescription desc = loadRobotDescription(test::pandaYamlPath());
  ASSERT_EQ(desc.model.dof(), 7);
  EXPECT_EQ(desc.model.frames[static_cast<std::size_t>(desc.tcp_frame)].name, "panda_hand_tcp");
  const double acc[7] = {15, 7.5, 10, 12.5, 15, 20, 20};
  for (int i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(desc.model.joints[i].limits.a_max_rad_s2, acc[i]);
  ASSERT_EQ(desc.capsules.size(), 11u);
  EXPECT_EQ(desc.self_pairs.size(), 17u);
  // hand_a is given in the hand frame; in the link7 body it is the sheet's link7-frame capsule.
  const LinkCapsule& hand_a = desc.capsules[9];
  EXPECT_EQ(hand_a.name, "hand_a");
  EXPECT_EQ(hand_a.body, 7);
  EXPECT_LT((hand_a.capsule_body.p0 - Eigen::Vector3d(-0.0354, -0.0354, 0.147)).norm(), 1e-4);
  EXPECT_LT((hand_a.capsule_body.p1 - Eigen::Vector3d(0.0354, 0.0354, 0.147)).norm(), 1e-4);
  ASSERT_EQ(desc.follower_gains.kp_Nm_rad.size(), 7u);
  EXPECT_DOUBLE_EQ(desc.follower_gains.kp_Nm_rad[0], 600.0);
  EXPECT_DOUBLE_EQ(desc.follower_gains.kd_Nms_rad[6], 15.0);
  EXPECT_LT((desc.ready_pose_rad - test::qReady()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(desc.model.joints[0].limits.v_max_rad_s, 2.175);  // no working speeds: the URDF's
  EXPECT_TRUE(desc.collision_hulls_path.empty());
  for (const auto& [a, b] : desc.self_pairs) {
    EXPECT_LT(a, b);
    EXPECT_NE(desc.capsules[static_cast<std::size_t>(a)].body, desc.capsules[static_cast<std::size_t>(b)].body);
  }
}

double minSelfClearance(const RobotDescription& desc, const Eigen::VectorXd& q, std::string* worst_pair) {
  std::vector<Eigen::Isometry3d> X;
  forwardKinematics(desc.model, q, X);
  double worst = 1e9;
  for (const auto& [a, b] : desc.self_pairs) {
    const LinkCapsule& A = desc.capsules[static_cast<std::size_t>(a)];
    const LinkCapsule& B = desc.capsules[static_cast<std::size_t>(b)];
    const auto& XA = X[static_cast<std::size_t>(A.body)];
    const auto& XB = X[static_cast<std::size_t>(B.body)];
    const double clearance = segmentDistance(XA * A.capsule_body.p0, XA * A.capsule_body.p1,
                                             XB * B.capsule_body.p0, XB * B.capsule_body.p1) -
                             A.capsule_body.radius - B.capsule_body.radius;
    if (clearance < worst) {
      worst = clearance;
      *worst_pair = A.name + "/" + B.name;
    }
  }
  return worst;
}

TEST(RobotDescriptionTest, NoSelfPairInContactAtReadyAndZero) {
  const RobotDescription desc = loadRobotDescription(test::pandaYamlPath());
  std::string pair;
  const double ready = minSelfClearance(desc, test::qReady(), &pair);
  std::printf("min self-pair clearance at q_ready: %.4f m (%s)\n", ready, pair.c_str());
  EXPECT_GT(ready, 0.0) << pair;
  const double zero = minSelfClearance(desc, Eigen::VectorXd::Zero(7), &pair);
  std::printf("min self-pair clearance at q = 0:   %.4f m (%s)\n", zero, pair.c_str());
  EXPECT_GT(zero, 0.0) << pair;
}

TEST(RobotDescriptionTest, SelfPairsCanCollideSomewhereInTheJointRange) {
  // The pairs are there because the arm can fold onto itself: a random search finds contacts.
  const RobotDescription desc = loadRobotDescription(test::pandaYamlPath());
  std::mt19937 rng(9);
  std::string pair;
  int in_contact = 0;
  for (int k = 0; k < 2000; ++k)
    if (minSelfClearance(desc, test::randomState(desc.model, rng).q, &pair) < 0.0) ++in_contact;
  EXPECT_GT(in_contact, 0);
}

class BadYamlTest : public ::testing::Test {
 protected:
  std::string dir = (std::filesystem::temp_directory_path() /
                     ("cosmik_yaml_test_" + std::to_string(::getpid()))).string();
  std::string original = test::readText(test::pandaYamlPath());
  void SetUp() override { std::filesystem::create_directories(dir); }
  void TearDown() override { std::filesystem::remove_all(dir); }

  /// panda.yaml with `from` replaced by `to`, the urdf key made absolute.
  std::string write(const std::string& from, const std::string& to) {
    std::string text = original;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const auto u = text.find("urdf: panda.urdf");
    text.replace(u, 16, "urdf: " + test::pandaUrdfPath());
    const std::string path = dir + "/panda.yaml";
    test::writeText(path, text);
    return path;
  }
  static std::string errorOf(const std::string& path) {
    try {
      (void)loadRobotDescription(path);
    } catch (const ModelError& e) {
      return e.what();
    }
    return "<no error>";
  }
};

TEST_F(BadYamlTest, ReportsKeyAndReason) {
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"p1: [0.0, 0.0, 0.06],  radius: 0.06}\n  - {name: link5a", "p1: [0.0, 0.0, 0.06],  radius: -0.1}\n  - {name: link5a",
       "panda.yaml: capsules[3].radius: must be > 0, got -0.1"},
      {"link: panda_link6", "link: panda_leftfinger", "capsules[6].link: link 'panda_leftfinger' is not on the chain"},
      {"p0: [0.0, 0.0, -0.333]", "p0: [0.0, -0.333]", "capsules[0].p0: expected a list of 3 numbers"},
      {"p0: [0.0, 0.0, -0.333]", "p0: [0.0, .nan, -0.333]", "capsules[0].p0[1]: must be finite"},
      {"radius: 0.025", "radius: thin", "capsules[5].radius: expected a number, got 'thin'"},
      {"{name: link2, ", "{name: link1, ", "capsules[1].name: duplicate name 'link1'"},
      {"[15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]", "[15.0, 7.5, 10.0]", "acceleration_limits_rad_s2: expected 7 entries"},
      {"[15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]", "[15.0, 7.5, 10.0, 0.0, 15.0, 20.0, 20.0]", "acceleration_limits_rad_s2[3]: must be > 0, got 0"},
      {"tcp_frame: panda_hand_tcp", "tcp_frame: gripper", "tcp_frame: link 'gripper' is not on the chain"},
      {"tcp_frame: panda_hand_tcp\n", "", "tcp_frame: required"},
      {"  - [link1, link5a]", "  - [link1, link9]", "self_collision_pairs[0][1]: unknown capsule 'link9'"},
      {"  - [link1, link5a]", "  - [link7a, hand_a]", "self_collision_pairs[0]: capsules 'link7a' and 'hand_a' are on the same rigid body"},
      {"  - [link1, link5b]", "  - [link5a, link1]", "self_collision_pairs[1]: duplicate pair"},
      {"  - [link1, link5a]", "  - [link1]", "self_collision_pairs[0]: expected [capsule name, capsule name]"},
      {"capsules:\n", "capsules: [\n", "panda.yaml: not valid YAML"},
      // Gains, the ready pose and the working speeds are the robot's data, checked like the rest.
      {"  kd_Nms_rad: [50, 50, 50, 50, 30, 25, 15]\n", "", "follower_gains.kd_Nms_rad: required"},
      {"kp_Nm_rad: [600, 600, 600, 600, 250, 150, 50]", "kp_Nm_rad: [600, 600, -1, 600, 250, 150, 50]",
       "follower_gains.kp_Nm_rad[2]: must be finite and >= 0, got -1"},
      {"kp_Nm_rad: [600, 600, 600, 600, 250, 150, 50]", "kp_Nm_rad: [600, 600]", "follower_gains.kp_Nm_rad: expected 7 entries"},
      {"ready_pose_rad: [0.0, ", "ready_pose_rad: [3.5, ",
       "ready_pose_rad[0]: 3.5 rad is outside the limits of joint 'panda_joint1' [-2.8973, 2.8973]"},
      {"ready_pose_rad: [0.0, ", "velocity_limits_rad_s: [2.0, 2.0, 2.0, 2.0, 3.0, 2.0, 2.0]\nready_pose_rad: [0.0, ",
       "velocity_limits_rad_s[4]: 3 rad/s is above the URDF's velocity limit of joint 'panda_joint5' (2.61 rad/s)"},
      {"tip_link: panda_hand_tcp", "tip_link: panda_hand_tcpx", "link 'panda_hand_tcpx': tip link not found"},
      {"base_link: panda_link0\n", "base_link: panda_link0\nbase_lnk: panda_link0\n", "panda.yaml: base_lnk: unknown key"},
      // A key given twice, at every depth: YAML would keep one of the two without a word.
      {"tcp_frame: panda_hand_tcp\n", "tcp_frame: panda_hand_tcp\ntcp_frame: panda_link8\n", "panda.yaml: tcp_frame: given twice"},
      {"{name: link2, ", "{name: link2, name: link2b, ", "panda.yaml: capsules[1].name: given twice"},
  };
  for (const Case& c : cases) {
    const std::string msg = errorOf(write(c.from, c.to));
    EXPECT_NE(msg.find(c.expected), std::string::npos) << "got: " << msg << "\nwanted: " << c.expected;
  }
  EXPECT_NE(errorOf(dir + "/missing.yaml").find("missing.yaml: cannot read the file"), std::string::npos);
}

}  // namespace
}  // namespace cosmik::model
