// OpenArm's robot description: its values, its kinematics and dynamics against MuJoCo loading
// the URDF by itself, and the zero pose against the published joint offsets summed by hand.
#include <gtest/gtest.h>

#include "planner/geometry/capsule_capsule.hpp"
#include "planner/model/dynamics.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "test_support.hpp"

namespace cosmik::model {
namespace {

const std::string kYaml = std::string(COSMIK_SOURCE_DIR) + "/planner/robots/openarm/openarm.yaml";
const std::string kUrdf = std::string(COSMIK_SOURCE_DIR) + "/planner/robots/openarm/openarm.urdf";

TEST(OpenArmTest, LoadsWithThePublishedLimitsAndItsOwnData) {
  const RobotDescription d = loadRobotDescription(kYaml);
  ASSERT_EQ(d.model.dof(), 7);
  EXPECT_EQ(d.model.frames[static_cast<std::size_t>(d.tcp_frame)].name, "openarm_hand_tcp");
  // openarm_description config/arm/v10/joint_limits.yaml (the parameter sheet, section 7).
  const double lo[7] = {-1.396263, -1.745329, -1.570796, 0.0, -1.570796, -0.785398, -1.570796};
  const double hi[7] = {3.490659, 1.745329, 1.570796, 2.443461, 1.570796, 0.785398, 1.570796};
  const double effort[7] = {40, 40, 27, 27, 7, 7, 7};
  for (std::size_t j = 0; j < 7; ++j) {
    const JointLimits& l = d.model.joints[j].limits;
    EXPECT_EQ(d.model.joints[j].name, "openarm_joint" + std::to_string(j + 1));
    EXPECT_DOUBLE_EQ(l.q_min_rad, lo[j]);
    EXPECT_DOUBLE_EQ(l.q_max_rad, hi[j]);
    EXPECT_DOUBLE_EQ(l.tau_max_Nm, effort[j]);
    EXPECT_GT(l.a_max_rad_s2, 0.0);
    EXPECT_LE(l.v_max_rad_s, 3.0);  // the working speeds of the YAML, below the motors' of the URDF
  }
  ASSERT_EQ(d.follower_gains.kp_Nm_rad.size(), 7u);
  ASSERT_EQ(d.follower_gains.kd_Nms_rad.size(), 7u);
  EXPECT_EQ(d.ready_pose_rad.size(), 7);
  EXPECT_FALSE(d.collision_hulls_path.empty());
  // Arm links 1..7 plus the hand (fused into link 7): 8 moving capsules and the base's.
  EXPECT_EQ(d.capsules.size(), 9u);
  double mass = 0.0;
  for (const Body& b : d.model.bodies) mass += b.mass_kg;
  // Published link masses 1.143 + 1.142 + 0.278 + 1.074 + 0.560 + 0.551 + 0.385 + 0.386 kg,
  // hand 0.3 kg and two fingers 0.036 kg.
  EXPECT_NEAR(mass, 5.5187 + 0.372, 2e-3);
}

TEST(OpenArmTest, ZeroPoseStandsStraightUpAsPublished) {
  const RobotDescription d = loadRobotDescription(kYaml);
  std::vector<Eigen::Isometry3d> X;
  forwardKinematics(d.model, Eigen::VectorXd::Zero(7), X);
  // kinematics.yaml joint origins summed (all rotations identity at q = 0), then the flange
  // (1e-6, 0.0205, 0), the hand (0, -0.025, 0.1001) and the TCP (0, 0, 0.08).
  const Eigen::Vector3d p_tcp(1e-6, 0.0205 - 0.025, 0.0625 + 0.06 + 0.06625 + 0.15375 + 0.0955 + 0.1205 + 0.1001 + 0.08);
  const Eigen::Isometry3d X_tcp = framePose(d.model, X, d.tcp_frame);
  EXPECT_LT((X_tcp.translation() - p_tcp).norm(), 1e-12);
  EXPECT_LT((X_tcp.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
}

TEST(OpenArmTest, EveryFrameMatchesMujocoLoadingTheUrdf) {
  const RobotDescription d = loadRobotDescription(kYaml);
  const RobotModel& model = d.model;
  test::MujocoModel mj(kUrdf);
  ASSERT_EQ(mj.m()->nq, 7);
  std::vector<int> mj_body(model.frames.size());
  for (std::size_t f = 0; f < model.frames.size(); ++f) {
    mj_body[f] = mj_name2id(mj.m(), mjOBJ_BODY, model.frames[f].name.c_str());
    ASSERT_GE(mj_body[f], 0) << model.frames[f].name;
  }
  std::vector<Eigen::Isometry3d> X;
  std::mt19937 rng(11);
  double worst_pos = 0.0, worst_rot = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const auto s = test::randomState(model, rng);
    for (int i = 0; i < 7; ++i) mj.d()->qpos[i] = s.q[i];
    mj_kinematics(mj.m(), mj.d());
    forwardKinematics(model, s.q, X);
    for (std::size_t f = 0; f < model.frames.size(); ++f) {
      const Eigen::Isometry3d Xf = framePose(model, X, static_cast<int>(f));
      const mjtNum* p = mj.d()->xpos + 3 * mj_body[f];
      const mjtNum* q = mj.d()->xquat + 4 * mj_body[f];
      worst_pos = std::max(worst_pos, (Xf.translation() - Eigen::Vector3d(p[0], p[1], p[2])).norm());
      worst_rot = std::max(worst_rot,
                           (Xf.linear() - Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix()).cwiseAbs().maxCoeff());
    }
  }
  std::printf("OpenArm FK vs MuJoCo, 1000 states x %zu frames: max |dp| = %.3g m, max |dR| = %.3g\n", model.frames.size(),
              worst_pos, worst_rot);
  EXPECT_LT(worst_pos, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);
}

TEST(OpenArmTest, RneaMatchesMujocoInverse) {
  const RobotDescription d = loadRobotDescription(kYaml);
  test::MujocoModel mj(kUrdf);  // rigid body only
  RneaWorkspace ws(7);
  Eigen::VectorXd tau(7);
  std::mt19937 rng(5);
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const auto s = test::randomState(d.model, rng);
    for (int i = 0; i < 7; ++i) {
      mj.d()->qpos[i] = s.q[i];
      mj.d()->qvel[i] = s.v[i];
      mj.d()->qacc[i] = s.a[i];
    }
    mj_inverse(mj.m(), mj.d());
    inverseDynamics(d.model, s.q, s.v, s.a, tau, ws);
    for (int i = 0; i < 7; ++i) {
      worst = std::max(worst, std::abs(tau[i] - mj.d()->qfrc_inverse[i]));
      largest = std::max(largest, std::abs(tau[i]));
    }
  }
  std::printf("OpenArm RNEA vs mj_inverse, 1000 states: max |dtau| = %.3g N m (max |tau| = %.2f N m)\n", worst, largest);
  // MuJoCo keeps each inertia as principal moments from an iterative eigensolver (~1e-6 kg m^2).
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(largest, 1.0);
}

// Which pairs the self-collision check needs, by sampling the joint space (not a proof: between
// samples a clearance can dip a little lower): every listed pair comes within the robot's self
// margin somewhere inside the limits and is beyond it at the zero and ready poses (within it, every
// plan would start in violation); every unlisted pair on non-adjacent bodies stays beyond the
// margin everywhere sampled, unless its capsules overlap already at q = 0 (neighbours around a
// joint: a check would flag every state).
TEST(OpenArmTest, SelfPairsAreThePairsTheJointRangesLetMeet) {
  const RobotDescription d = loadRobotDescription(kYaml);
  ASSERT_TRUE(d.self_collision_margin_m.has_value());
  const double kMargin = *d.self_collision_margin_m;
  EXPECT_LT(kMargin, mppi::MppiConfig{}.safety_margin_m);
  const std::size_t n = d.capsules.size();
  std::vector<std::vector<double>> least(n, std::vector<double>(n, 1e9));
  std::vector<Eigen::Isometry3d> X;
  std::vector<geometry::Capsule> w;
  const auto clearances = [&](const Eigen::VectorXd& q, std::vector<std::vector<double>>& out) {
    forwardKinematics(d.model, q, X);
    placeCapsules(d, X, w);
    for (std::size_t a = 0; a < n; ++a)
      for (std::size_t b = a + 1; b < n; ++b)
        out[a][b] = std::min(out[a][b], geometry::capsuleCapsule(w[a], w[b]).clearance());
  };
  std::mt19937 rng(17);
  for (int k = 0; k < 100000; ++k) clearances(test::randomState(d.model, rng).q, least);
  std::vector<std::vector<double>> at_zero(n, std::vector<double>(n, 1e9)), at_ready = at_zero;
  clearances(Eigen::VectorXd::Zero(7), at_zero);
  clearances(d.ready_pose_rad, at_ready);
  const auto listed = [&](std::size_t a, std::size_t b) {
    for (const auto& [la, lb] : d.self_pairs)
      if (static_cast<std::size_t>(la) == a && static_cast<std::size_t>(lb) == b) return true;
    return false;
  };
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const int gap = std::abs(d.capsules[b].body - d.capsules[a].body);
      if (gap < 2) continue;
      const bool is_listed = listed(a, b);
      std::printf("%-6s %-6s %-8s least %7.1f mm, zero %7.1f mm, ready %7.1f mm\n", d.capsules[a].name.c_str(),
                  d.capsules[b].name.c_str(), is_listed ? "listed" : "unlisted", 1e3 * least[a][b], 1e3 * at_zero[a][b],
                  1e3 * at_ready[a][b]);
      const std::string pair = d.capsules[a].name + "/" + d.capsules[b].name;
      if (is_listed) {
        EXPECT_LT(least[a][b], kMargin) << pair << " never comes near inside the limits";
        EXPECT_GT(at_zero[a][b], kMargin) << pair << " within the margin at q = 0";
        EXPECT_GT(at_ready[a][b], kMargin) << pair << " within the margin at the ready pose";
      } else if (at_zero[a][b] > 0.0) {
        EXPECT_GT(least[a][b], kMargin) << pair << " comes within the margin but is not listed";
      }
    }
}

}  // namespace
}  // namespace cosmik::model
