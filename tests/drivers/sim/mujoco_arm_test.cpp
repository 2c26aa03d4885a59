#include "drivers/sim/mujoco_arm.hpp"

#include <cstdlib>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "planner/model/dynamics.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/model/robot_description.hpp"
#include "tests/support/allocation_counter.hpp"

// MuJoCo allocates through its own hook: route it through the test's allocation counter too.
namespace {
void* countingMujocoMalloc(std::size_t size) {
  cosmik::test::countForeignAllocation();
  return std::aligned_alloc(64, (size + 63) / 64 * 64);  // MuJoCo expects 8-byte alignment at least
}
void countingMujocoFree(void* p) { std::free(p); }
}  // namespace

namespace cosmik::sim {
namespace {

std::string urdfPath() { return std::string(COSMIK_SOURCE_DIR) + "/planner/robots/panda/panda.urdf"; }
std::string yamlPath() { return std::string(COSMIK_SOURCE_DIR) + "/planner/robots/panda/panda.yaml"; }

Eigen::VectorXd qReady() {
  Eigen::VectorXd q(7);
  q << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4;
  return q;
}

class MujocoArmTest : public ::testing::Test {
 protected:
  model::RobotDescription desc = model::loadRobotDescription(yamlPath());
  model::RneaWorkspace ws{7};
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(7);

  /// Steps `arm` for `steps` with gravity compensation from the model plus `extra_Nm`.
  void holdWithGravity(MujocoArm& arm, int steps, const Eigen::VectorXd& extra_Nm) {
    for (int k = 0; k < steps; ++k) {
      model::gravityTorque(desc.model, arm.q(), tau, ws);
      tau += extra_Nm;
      arm.step(tau);
    }
  }
};

TEST_F(MujocoArmTest, StartsAtResetStateAndAdvancesTime) {
  MujocoArm arm(urdfPath(), desc.model);
  EXPECT_EQ(arm.dof(), 7);
  EXPECT_DOUBLE_EQ(arm.timestep_s(), 0.001);
  arm.reset(qReady());
  EXPECT_LT((arm.q() - qReady()).norm(), 1e-15);
  EXPECT_EQ(arm.v().norm(), 0.0);
  EXPECT_EQ(arm.time_s(), 0.0);
  holdWithGravity(arm, 10, Eigen::VectorXd::Zero(7));
  EXPECT_NEAR(arm.time_s(), 0.010, 1e-12);
}

// Gravity compensation from our RNEA holds the plant still. Bound: the model's and MuJoCo's
// gravity agree to ~1e-9 N m here (the sheet's inertia rounding in MuJoCo does not enter g,
// only mass and CoM do), damping and friction loss produce no force at v = 0, and the friction
// loss (0.15-0.3 N m, a soft constraint in MuJoCo) opposes whatever tiny residual there is. A
// residual of 1e-9 N m on the lightest joint (~0.05 kg m^2 with armature) moves it by
// 0.5 * 2e-8 * 2^2 = 4e-8 rad in 2 s even without friction, so 1e-6 rad leaves a wide margin
// while still catching any real model/plant mismatch (a 1% mass error gives ~mrad).
TEST_F(MujocoArmTest, GravityCompensationHoldsReadyForTwoSeconds) {
  MujocoArm arm(urdfPath(), desc.model);
  arm.reset(qReady());
  holdWithGravity(arm, 2000, Eigen::VectorXd::Zero(7));
  const double drift = (arm.q() - qReady()).cwiseAbs().maxCoeff();
  std::printf("drift after 2 s of gravity compensation at q_ready: %.3g rad (|v| = %.3g rad/s)\n",
              drift, arm.v().cwiseAbs().maxCoeff());
  EXPECT_NEAR(arm.time_s(), 2.0, 1e-9);
  EXPECT_LT(drift, 1e-6);

  // Same without friction loss or damping: nothing but the model's gravity holds it.
  PlantConfig frictionless;
  frictionless.damping_Nms_rad.clear();
  frictionless.frictionloss_Nm.clear();
  MujocoArm bare(urdfPath(), desc.model, frictionless);
  bare.reset(qReady());
  holdWithGravity(bare, 2000, Eigen::VectorXd::Zero(7));
  const double bare_drift = (bare.q() - qReady()).cwiseAbs().maxCoeff();
  std::printf("same without damping/friction loss: %.3g rad\n", bare_drift);
  EXPECT_LT(bare_drift, 1e-6);
}

TEST_F(MujocoArmTest, WithoutTorqueTheArmFalls) {
  MujocoArm arm(urdfPath(), desc.model);
  arm.reset(qReady());
  for (int k = 0; k < 500; ++k) arm.step(Eigen::VectorXd::Zero(7));
  const Eigen::VectorXd dq = arm.q() - qReady();
  std::printf("zero torque for 0.5 s: max |dq| = %.3f rad (joint %d)\n", dq.cwiseAbs().maxCoeff(),
              [&] { Eigen::Index i; dq.cwiseAbs().maxCoeff(&i); return static_cast<int>(i) + 1; }());
  EXPECT_GT(dq.cwiseAbs().maxCoeff(), 0.3);
  // Joint 4 carries the largest holding torque at q_ready (g4 = +18.6 N m for the arm alone, more
  // with the hand), so gravity itself acts as -g4: the elbow folds further closed.
  EXPECT_LT(dq[3], -0.1);
}

TEST_F(MujocoArmTest, TorqueStepOnJointOneAcceleratesItInItsDirection) {
  // Joint 1 is vertical: gravity does not act on it. With gravity compensation only, the other
  // joints are free, so a step of 5 N m gives joint 1 the initial acceleration
  // [(M + armature I)^-1 e1]_1 * (5 - friction loss), with M from the model's RNEA columns.
  Eigen::VectorXd g(7), column(7);
  model::gravityTorque(desc.model, qReady(), g, ws);
  const PlantConfig config;
  Eigen::MatrixXd M(7, 7);
  for (int j = 0; j < 7; ++j) {
    model::inverseDynamics(desc.model, qReady(), Eigen::VectorXd::Zero(7), Eigen::VectorXd::Unit(7, j),
                           column, ws);
    M.col(j) = column - g;
  }
  for (int j = 0; j < 7; ++j) M(j, j) += config.armature_kgm2[static_cast<std::size_t>(j)];
  const double a_expected =
      M.ldlt().solve(Eigen::VectorXd::Unit(7, 0))[0] * (5.0 - config.frictionloss_Nm[0]);
  for (double sign : {1.0, -1.0}) {
    MujocoArm arm(urdfPath(), desc.model);
    arm.reset(qReady());
    holdWithGravity(arm, 100, sign * 5.0 * Eigen::VectorXd::Unit(7, 0));
    const double a_measured = arm.v()[0] / arm.time_s();
    std::printf("joint 1 step %+.0f N m: v1 = %+.4f rad/s after 0.1 s, mean a = %+.3f, rigid estimate %+.3f rad/s^2\n",
                sign * 5.0, arm.v()[0], a_measured, sign * a_expected);
    EXPECT_GT(sign * arm.v()[0], 0.0);
    EXPECT_GT(sign * (arm.q()[0] - qReady()[0]), 0.0);
    // Damping (0.3 N m s/rad) and the configuration change over 0.1 s keep it near the estimate.
    EXPECT_GT(sign * a_measured, 0.85 * a_expected);
    EXPECT_LT(sign * a_measured, 1.05 * a_expected);
  }
}

TEST_F(MujocoArmTest, TorqueIsClampedToEffortLimitsAndCounted) {
  MujocoArm arm(urdfPath(), desc.model);
  arm.reset(qReady());
  Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
  command[0] = 200.0;   // limit 87
  command[4] = -50.0;   // limit 12
  command[6] = 11.9;    // inside
  arm.step(command);
  EXPECT_EQ(arm.clampCount(), 2);
  EXPECT_DOUBLE_EQ(arm.appliedTorque()[0], 87.0);
  EXPECT_DOUBLE_EQ(arm.appliedTorque()[4], -12.0);
  EXPECT_DOUBLE_EQ(arm.appliedTorque()[6], 11.9);
  arm.step(command);
  EXPECT_EQ(arm.clampCount(), 4);

  command.setZero();
  command[2] = std::numeric_limits<double>::quiet_NaN();
  arm.step(command);
  EXPECT_EQ(arm.nonFiniteCount(), 1);
  EXPECT_EQ(arm.clampCount(), 4);
  EXPECT_EQ(arm.appliedTorque()[2], 0.0);
  EXPECT_TRUE(arm.q().allFinite());
}

TEST_F(MujocoArmTest, StepDoesNotAllocate) {
  mju_user_malloc = countingMujocoMalloc;
  mju_user_free = countingMujocoFree;
  {
    MujocoArm arm(urdfPath(), desc.model);
    arm.reset(qReady());
    Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
    command[0] = 100.0;  // exercise the clamping path too
    double sink = 0.0;
    std::uint64_t allocations = 0;
    {
      cosmik::test::AllocationCounter counter;
      for (int k = 0; k < 1000; ++k) {
        arm.step(command);
        sink += arm.q()[0] + arm.v()[0] + arm.time_s();
      }
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0u);
    EXPECT_TRUE(std::isfinite(sink));
  }
  mju_user_malloc = nullptr;
  mju_user_free = nullptr;
}

// ---- contacts (PlantConfig::contacts) -----------------------------------------------------------

/// A box in the world frame, axis-aligned. [m]
geometry::Box worldBox(const Eigen::Vector3d& centre_m, const Eigen::Vector3d& half_extents_m) {
  geometry::Box b;
  b.X_frame_box.translation() = centre_m;
  b.half_extents = half_extents_m;
  return b;
}

// The geoms add no mass and the reloaded model keeps the URDF's parameters bit for bit: with
// the obstacle out of reach, the same torques give the same motion as the plant without geoms.
TEST_F(MujocoArmTest, ContactGeomsOutOfReachChangeNothing) {
  PlantConfig with_geoms;
  with_geoms.contacts.capsules = desc.capsules;
  with_geoms.contacts.obstacles = {worldBox({3.0, 3.0, 0.5}, {0.2, 0.2, 0.2})};
  MujocoArm plain(urdfPath(), desc.model);
  MujocoArm geoms(urdfPath(), desc.model, with_geoms);
  plain.reset(qReady());
  geoms.reset(qReady());
  Eigen::VectorXd command(7);
  double gap = 0.0;
  for (int k = 0; k < 2000; ++k) {
    model::gravityTorque(desc.model, plain.q(), tau, ws);
    for (int j = 0; j < 7; ++j) command[j] = tau[j] + 3.0 * std::sin(0.004 * k + j);
    plain.step(command);
    geoms.step(command);
    gap = std::max({gap, (plain.q() - geoms.q()).cwiseAbs().maxCoeff(), (plain.v() - geoms.v()).cwiseAbs().maxCoeff()});
    ASSERT_FALSE(geoms.inContact()) << "step " << k;
  }
  std::printf("2 s of the same torques with and without geoms: largest |dq|, |dv| %.3g\n", gap);
  EXPECT_GT((plain.q() - qReady()).cwiseAbs().maxCoeff(), 0.1);  // it did move
  EXPECT_EQ(gap, 0.0);
  EXPECT_EQ(geoms.contactForce_N(), 0.0);
}

// A box under the hand at q_ready; gravity compensation plus a 30 N push down at the TCP (and
// joint damping). Without the box the hand goes down by more than 15 cm in 1.5 s; with it, the
// hand stops on the box top, the plant sees a contact force of the push's order and the TCP
// never gets below the top.
TEST_F(MujocoArmTest, TheArmPushedIntoABoxStopsThereAndFeelsTheContactForce) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(desc.model, qReady(), X);
  const Eigen::Vector3d tcp0 = model::framePose(desc.model, X, desc.tcp_frame).translation();
  const double top_z = tcp0.z() - 0.10;
  PlantConfig config;
  config.contacts.capsules = desc.capsules;
  config.contacts.obstacles = {worldBox({tcp0.x(), tcp0.y(), top_z - 0.05}, {0.15, 0.15, 0.05})};

  const Eigen::Vector3d push_N(0.0, 0.0, -30.0);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 7);
  struct Outcome {
    double min_tcp_z = 1e9, final_tcp_z = 0.0, final_speed = 0.0, first_contact_s = -1.0, force_N = 0.0;
  };
  const auto push = [&](MujocoArm& arm) {
    Outcome o;
    arm.reset(qReady());
    for (int k = 0; k < 1500; ++k) {
      model::forwardKinematics(desc.model, arm.q(), X);
      model::frameJacobian(desc.model, X, desc.tcp_frame, J);
      model::gravityTorque(desc.model, arm.q(), tau, ws);
      tau += J.topRows<3>().transpose() * push_N - 2.0 * arm.v();
      arm.step(tau);
      if (arm.inContact() && o.first_contact_s < 0.0) o.first_contact_s = arm.time_s();
      model::forwardKinematics(desc.model, arm.q(), X);
      o.min_tcp_z = std::min(o.min_tcp_z, model::framePose(desc.model, X, desc.tcp_frame).translation().z());
    }
    o.final_tcp_z = model::framePose(desc.model, X, desc.tcp_frame).translation().z();
    o.final_speed = arm.v().cwiseAbs().maxCoeff();
    o.force_N = arm.contactForce_N();
    return o;
  };
  MujocoArm free_arm(urdfPath(), desc.model);
  const Outcome free = push(free_arm);
  MujocoArm boxed_arm(urdfPath(), desc.model, config);
  const Outcome boxed = push(boxed_arm);
  std::printf("push without box: TCP z %.3f -> %.3f m; with box (top %.3f m): first contact %.3f s, TCP z min %.3f, "
              "final %.3f m, |v| %.3g rad/s, contact force %.1f N (%.2f, %.2f, %.2f)\n",
              tcp0.z(), free.final_tcp_z, top_z, boxed.first_contact_s, boxed.min_tcp_z, boxed.final_tcp_z,
              boxed.final_speed, boxed.force_N, boxed_arm.contactForce_world().x(), boxed_arm.contactForce_world().y(),
              boxed_arm.contactForce_world().z());
  EXPECT_LT(free.final_tcp_z, tcp0.z() - 0.15);
  EXPECT_FALSE(free_arm.inContact());
  EXPECT_EQ(free.force_N, 0.0);

  EXPECT_GT(boxed.first_contact_s, 0.0);
  EXPECT_TRUE(boxed_arm.inContact());
  EXPECT_GT(boxed.min_tcp_z, top_z);          // the hand (below the TCP by its capsule) rests on the top
  EXPECT_LT(boxed.final_tcp_z, top_z + 0.03);  // ... and did come down to it
  EXPECT_LT(boxed.final_speed, 0.01);
  // The box holds the push: an upward force of its order (the push acts at the TCP, the box at the
  // hand capsule, so the joint torques balance with a force that is not exactly 30 N).
  EXPECT_GT(boxed_arm.contactForce_world().z(), 15.0);
  EXPECT_LT(boxed.force_N, 60.0);
}

TEST_F(MujocoArmTest, StepWithContactsAndAnExternalForceDoesNotAllocate) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(desc.model, qReady(), X);
  const Eigen::Vector3d tcp0 = model::framePose(desc.model, X, desc.tcp_frame).translation();
  PlantConfig config;
  config.contacts.capsules = desc.capsules;
  config.contacts.obstacles = {worldBox({tcp0.x(), tcp0.y(), tcp0.z() - 0.12}, {0.15, 0.15, 0.05})};
  mju_user_malloc = countingMujocoMalloc;
  mju_user_free = countingMujocoFree;
  {
    MujocoArm arm(urdfPath(), desc.model, config);
    arm.reset(qReady());
    const int hand = arm.bodyId("panda_hand");
    Eigen::VectorXd command = Eigen::VectorXd::Zero(7);
    double sink = 0.0;
    std::uint64_t allocations = 0;
    bool touched = false;
    {
      cosmik::test::AllocationCounter counter;
      arm.setExternalForce(hand, Eigen::Vector3d(0.0, 0.0, -40.0), tcp0);
      for (int k = 0; k < 1000; ++k) {
        model::gravityTorque(desc.model, arm.q(), tau, ws);
        arm.step(tau);
        touched = touched || arm.inContact();
        sink += arm.q()[0] + arm.contactForce_N();
      }
      arm.clearExternalForces();
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0u);
    EXPECT_TRUE(touched);  // the contact path ran
    EXPECT_TRUE(std::isfinite(sink));
  }
  mju_user_malloc = nullptr;
  mju_user_free = nullptr;
}

TEST_F(MujocoArmTest, RejectsMalformedContactGeometry) {
  PlantConfig bad_radius;
  bad_radius.contacts.capsules = desc.capsules;
  bad_radius.contacts.capsules[2].capsule_body.radius = 0.0;
  EXPECT_THROW(MujocoArm(urdfPath(), desc.model, bad_radius), SimError);
  PlantConfig bad_box;
  bad_box.contacts.obstacles = {worldBox({0.5, 0.0, 0.2}, {0.1, -0.1, 0.1})};
  EXPECT_THROW(MujocoArm(urdfPath(), desc.model, bad_box), SimError);
  PlantConfig bad_body;
  bad_body.contacts.capsules = {desc.capsules[0]};
  bad_body.contacts.capsules[0].body = 0;  // the fixed base is no moving body
  EXPECT_THROW(MujocoArm(urdfPath(), desc.model, bad_body), SimError);
  MujocoArm arm(urdfPath(), desc.model);
  EXPECT_THROW(static_cast<void>(arm.bodyId("panda_link42")), SimError);
  EXPECT_GT(arm.bodyId("panda_hand"), 0);
}

TEST_F(MujocoArmTest, RejectsBadConfigAndFiles) {
  PlantConfig wrong;
  wrong.damping_Nms_rad = {0.1, 0.1};
  EXPECT_THROW(MujocoArm(urdfPath(), desc.model, wrong), SimError);
  EXPECT_THROW(MujocoArm("/nonexistent/panda.urdf", desc.model), SimError);
  const model::RobotModel arm_only = desc.model;
  model::RobotModel renamed = arm_only;
  renamed.joints[2].name = "elbow";
  EXPECT_THROW(MujocoArm(urdfPath(), renamed), SimError);
}

}  // namespace
}  // namespace cosmik::sim
