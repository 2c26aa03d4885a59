#include "drivers/arm/joint_motor_fit.hpp"

#include <gtest/gtest.h>

#include "planner/model/robot_description.hpp"

namespace cosmik::arm {
namespace {

std::string source(const std::string& rel) { return std::string(COSMIK_SOURCE_DIR) + "/" + rel; }

std::string errorOf(const ArmDriverConfig& arm, const model::RobotModel& robot) {
  try {
    checkJointLimitsFitMotors(arm, robot, "cosmikd.yaml: arm");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

class JointMotorFit : public ::testing::Test {
 protected:
  model::RobotDescription openarm = model::loadRobotDescription(source("planner/robots/openarm/openarm.yaml"));
  ArmDriverConfig motors = loadArmDriverConfigFile(source("drivers/arm/openarm.yaml"));
};

// The shipped pairs fit: OpenArm on its Damiao motors, the Panda on the 2:1 DM8009s / DM4340s.
TEST_F(JointMotorFit, ShippedRobotsFitTheirMotors) {
  EXPECT_EQ(errorOf(motors, openarm.model), "(no error)");
  const model::RobotDescription panda = model::loadRobotDescription(source("planner/robots/panda/panda.yaml"));
  EXPECT_EQ(errorOf(loadArmDriverConfigFile(source("drivers/arm/panda_sim_arm.yaml")), panda.model), "(no error)");
}

// Each limit of a joint beyond its motor's range is refused, the motor's field named.
TEST_F(JointMotorFit, AJointLimitBeyondItsMotorsRangeIsRefusedWithTheFieldNamed) {
  // Joint 5 (DM4310, +-10 N m) with a 12 N m effort limit.
  model::RobotModel robot = openarm.model;
  robot.joints[4].limits.tau_max_Nm = 12.0;
  EXPECT_EQ(errorOf(motors, robot),
            "cosmikd.yaml: arm.motors[4].ranges.t_max_nm: joint 5 (openarm_joint5): effort limit 12 N m / gear_ratio 1 "
            "= 12 N m at the motor, beyond its range +-10 N m");

  // Joint 3 (DM4340, +-10 rad/s) allowed 12 rad/s.
  robot = openarm.model;
  robot.joints[2].limits.v_max_rad_s = 12.0;
  EXPECT_EQ(errorOf(motors, robot),
            "cosmikd.yaml: arm.motors[2].ranges.v_max_rad_s: joint 3 (openarm_joint3): velocity limit 12 rad/s x "
            "gear_ratio 1 = 12 rad/s at the motor, beyond its range +-10 rad/s");

  // Joint 1's range [-1.40, 3.49] rad fits +-12.5 rad; an offset of 10 rad moves its top end to
  // 13.49 rad at the motor, a direction of -1 and offset -10 its bottom end to -13.49 rad.
  ArmDriverConfig shifted = motors;
  shifted.motors[0].offset_rad = -10.0;
  EXPECT_EQ(errorOf(shifted, openarm.model),
            "cosmikd.yaml: arm.motors[0].ranges.p_max_rad: joint 1 (openarm_joint1): range [-1.39626, 3.49066] rad with "
            "offset_rad -10, direction 1, gear_ratio 1 spans motor positions [8.60374, 13.4907] rad, beyond the motor's "
            "[-12.5, 12.5]");
  shifted.motors[0].direction = -1.0;
  EXPECT_EQ(errorOf(shifted, openarm.model).rfind("cosmikd.yaml: arm.motors[0].ranges.p_min_rad: joint 1 (openarm_joint1): ", 0), 0u);

  // A gear stage multiplies the motor's speed: joint 1 at 2.5 rad/s behind 20:1 needs 50 rad/s
  // of a DM8009's 45, and divides the torque (40 / 20 = 2 N m fits).
  ArmDriverConfig geared = motors;
  geared.motors[0].gear_ratio = 20.0;
  geared.motors[0].ranges.p_max_rad = 1e5;
  geared.motors[0].ranges.p_min_rad = -1e5;
  const std::string e = errorOf(geared, openarm.model);
  EXPECT_EQ(e, "cosmikd.yaml: arm.motors[0].ranges.v_max_rad_s: joint 1 (openarm_joint1): velocity limit 2.5 rad/s x "
               "gear_ratio 20 = 50 rad/s at the motor, beyond its range +-45 rad/s");
}

TEST_F(JointMotorFit, AMotorListOfTheWrongLengthIsRefused) {
  ArmDriverConfig six = motors;
  six.motors.pop_back();
  EXPECT_EQ(errorOf(six, openarm.model), "cosmikd.yaml: arm.motors: 6 motors for a robot with 7 joints");
}

}  // namespace
}  // namespace cosmik::arm
