#pragma once
// Whether a robot's joint limits fit the motors that drive them: every position of a joint's
// range, its velocity limit and its effort limit, carried to the motor side through direction,
// offset and gear ratio, must lie inside the motor's MIT field ranges. A joint whose range runs
// past its motor's would have its commands clamped (the arm stops short or pushes less than the
// planner assumes) and its feedback saturate there, silently.
#include <string>

#include "drivers/arm/arm_driver_config.hpp"
#include "planner/model/robot_model.hpp"

namespace cosmik::arm {

/// Throws std::invalid_argument naming the motor's field and the joint's limit, e.g.
/// "arm.motors[2].ranges.v_max_rad_s: joint 3 (j3): velocity limit 12 rad/s x gear_ratio 1 = 12 rad/s
/// at the motor, beyond its range (DM4340: 10 rad/s)". `arm.motors` are in `robot`'s joint order.
void checkJointLimitsFitMotors(const ArmDriverConfig& arm, const model::RobotModel& robot,
                               const std::string& where = "arm");

}  // namespace cosmik::arm
