#include "drivers/arm/joint_motor_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cosmik::arm {

void checkJointLimitsFitMotors(const ArmDriverConfig& arm, const model::RobotModel& robot, const std::string& where) {
  if (arm.motors.size() != robot.joints.size())
    throw std::invalid_argument(where + ".motors: " + std::to_string(arm.motors.size()) + " motors for a robot with " +
                                std::to_string(robot.joints.size()) + " joints");
  // Limits equal to the range's end fit: a value at the end of a field encodes exactly.
  constexpr double kSlack = 1e-9;
  for (std::size_t j = 0; j < arm.motors.size(); ++j) {
    const MotorConfig& m = arm.motors[j];
    const model::Joint& joint = robot.joints[j];
    const model::JointLimits& lim = joint.limits;
    const can::MotorRanges& r = m.ranges;
    const std::string key = where + ".motors[" + std::to_string(j) + "].ranges.";
    const std::string who = "joint " + std::to_string(j + 1) + " (" + joint.name + ")";
    char why[512];

    // Motor position = direction * gear_ratio * (q - offset_rad), at both ends of the joint's range.
    const double p_a = m.direction * m.gear_ratio * (lim.q_min_rad - m.offset_rad);
    const double p_b = m.direction * m.gear_ratio * (lim.q_max_rad - m.offset_rad);
    const double p_lo = std::min(p_a, p_b), p_hi = std::max(p_a, p_b);
    if (p_lo < r.p_min_rad - kSlack || p_hi > r.p_max_rad + kSlack) {
      std::snprintf(why, sizeof why,
                    "%s: range [%g, %g] rad with offset_rad %g, direction %g, gear_ratio %g spans motor positions "
                    "[%g, %g] rad, beyond the motor's [%g, %g]",
                    who.c_str(), lim.q_min_rad, lim.q_max_rad, m.offset_rad, m.direction, m.gear_ratio, p_lo, p_hi,
                    r.p_min_rad, r.p_max_rad);
      throw std::invalid_argument(key + (p_hi > r.p_max_rad + kSlack ? "p_max_rad" : "p_min_rad") + ": " + why);
    }
    const double v_motor = lim.v_max_rad_s * m.gear_ratio;
    const double v_range = std::min(-r.v_min_rad_s, r.v_max_rad_s);
    if (v_motor > v_range + kSlack) {
      std::snprintf(why, sizeof why,
                    "%s: velocity limit %g rad/s x gear_ratio %g = %g rad/s at the motor, beyond its range +-%g rad/s",
                    who.c_str(), lim.v_max_rad_s, m.gear_ratio, v_motor, v_range);
      throw std::invalid_argument(key + "v_max_rad_s: " + why);
    }
    const double t_motor = lim.tau_max_Nm / m.gear_ratio;
    const double t_range = std::min(-r.t_min_nm, r.t_max_nm);
    if (t_motor > t_range + kSlack) {
      std::snprintf(why, sizeof why,
                    "%s: effort limit %g N m / gear_ratio %g = %g N m at the motor, beyond its range +-%g N m",
                    who.c_str(), lim.tau_max_Nm, m.gear_ratio, t_motor, t_range);
      throw std::invalid_argument(key + "t_max_nm: " + why);
    }
  }
}

}  // namespace cosmik::arm
