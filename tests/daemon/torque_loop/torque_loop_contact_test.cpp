// The torque loop's reaction to a contact its momentum observer detects, on the MuJoCo plant
// with collision geometry: the arm's swing into a box is detected within milliseconds of
// MuJoCo's first contact, the arm stops and holds (or yields), refuses plans until the contact is
// cleared, and takes them again after.
#include <cstdio>

#include <gtest/gtest.h>

#include "planner/model/kinematics.hpp"
#include "tests/daemon/torque_loop/loop_rig.hpp"

namespace cosmik::daemon::testing {
namespace {

Eigen::Vector3d tcpAt(const model::RobotDescription& robot, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(robot.model, q, X);
  return model::framePose(robot.model, X, robot.tcp_frame).translation();
}

/// A plant whose capsules touch a 10 cm box on the TCP's path, 0.73 of the way through the
/// shuttle's first move.
sim::PlantConfig plantWithABoxOnThePath(const CosineShuttle& shuttle) {
  const model::RobotDescription robot = model::loadRobotDescription(yamlPath());
  RefState at{Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7)};
  shuttle(shuttle.t0_s + 1.3, at);
  sim::PlantConfig plant;
  plant.contacts.capsules = robot.capsules;
  geometry::Box box;
  box.X_frame_box.translation() = tcpAt(robot, at.q);
  box.half_extents = Eigen::Vector3d::Constant(0.05);
  plant.contacts.obstacles.push_back(box);
  return plant;
}

struct Detection {
  double first_contact_s = -1.0;  ///< MuJoCo's first contact. [s]
  double detected_s = -1.0;       ///< the loop's kEventContact. [s]
  double force_at_detection_N = 0.0;
  int joint = -1;
};

/// Swings into the box under a replanning planner until the loop reports the contact.
Detection swingIntoTheBox(LoopRig& rig, const CosineShuttle& shuttle) {
  Detection d;
  for (int k = 0; k < 3000 && d.detected_s < 0; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlan(shuttle);
    }
    rig.cycle();
    if (d.first_contact_s < 0 && rig.arm.inContact()) d.first_contact_s = rig.arm.time_s();
    if ((rig.last.events & kEventContact) != 0) {
      d.detected_s = rig.arm.time_s();
      d.force_at_detection_N = rig.arm.contactForce_N();
      d.joint = rig.last.safety.contact_joint;
    }
  }
  return d;
}

TEST(TorqueLoopContact, ASwingIntoABoxIsDetectedAtOnceAndTheArmStopsAndHoldsUntilCleared) {
  const CosineShuttle shuttle{qReady(), 0.4, 1.2};
  LoopRig rig({}, qReady(), plantWithABoxOnThePath(shuttle));
  const Detection d = swingIntoTheBox(rig, shuttle);
  ASSERT_GE(d.first_contact_s, 0.0) << "the arm never touched the box";
  ASSERT_GE(d.detected_s, 0.0) << "the contact was not detected";
  const double latency_ms = (d.detected_s - d.first_contact_s) * 1e3;
  std::printf("contact detected %.0f ms after MuJoCo's first contact, on joint %d, %.1f N at detection, estimate %.2f N m\n",
              latency_ms, d.joint + 1, d.force_at_detection_N, rig.last.safety.contact_torque_Nm);
  EXPECT_LE(latency_ms, 20.0);
  EXPECT_GE(d.joint, 0);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kContact);
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  EXPECT_EQ(rig.last.counters.contacts, 1u);

  // It holds there: plans keep coming and none is followed; the arm comes to rest.
  for (int k = 0; k < 1000; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlan(shuttle);
    }
    rig.cycle();
    ASSERT_EQ(rig.last.mode, LoopMode::kHold) << "cycle " << k;
  }
  for (int j = 0; j < 7; ++j) EXPECT_LT(std::abs(rig.last.v_rad_s[static_cast<std::size_t>(j)]), 0.02);
  EXPECT_EQ(rig.last.counters.contacts, 1u) << "one contact, latched";

  // Cleared (operator RESUME): a plan that holds still is followed again.
  rig.loop.requestClearContactFromNonRT();
  Eigen::VectorXd q(7);
  for (int j = 0; j < 7; ++j) q[j] = rig.last.q_rad[static_cast<std::size_t>(j)];
  const auto still = [&](double, RefState& out) {
    out.q = q;
    out.v.setZero();
    out.a.setZero();
  };
  for (int k = 0; k < 100; ++k) {
    if (k % 20 == 0) {
      rig.beat();
      rig.publishPlan(still);
    }
    rig.cycle();
  }
  EXPECT_EQ(rig.last.mode, LoopMode::kTracking);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kNone);
  EXPECT_EQ(rig.last.safety.contact_joint, -1);
}

TEST(TorqueLoopContact, TheYieldReactionGivesUpThePositionAndEasesOffTheBox) {
  const CosineShuttle shuttle{qReady(), 0.4, 1.2};
  TorqueLoopConfig config;
  config.contact.reaction = ContactReaction::kYield;
  LoopRig rig(config, qReady(), plantWithABoxOnThePath(shuttle));
  const Detection d = swingIntoTheBox(rig, shuttle);
  ASSERT_GE(d.detected_s, 0.0) << "the contact was not detected";
  double force_after = 0.0;
  for (int k = 0; k < 500; ++k) {
    rig.cycle();
    force_after = rig.arm.contactForce_N();
    // Gravity compensation and damping: no position gain, no reference.
    for (int j = 0; j < 7; ++j) EXPECT_EQ(rig.loop.pendingCommand().kp_Nm_rad[static_cast<std::size_t>(j)], 0.0);
  }
  std::printf("yield: %.1f N at detection, %.1f N 0.5 s later\n", d.force_at_detection_N, force_after);
  EXPECT_LT(force_after, 0.5 * std::max(d.force_at_detection_N, 1.0));
  EXPECT_EQ(rig.last.mode, LoopMode::kHold);
  EXPECT_EQ(rig.last.fault_reason, FaultReason::kContact);
}

}  // namespace
}  // namespace cosmik::daemon::testing
