#pragma once
// cosmik-cli check-robot: the checks that tell whether a robot description is right before the
// arm is powered: the capsules' coverage of the collision meshes, the self-collision pairs at the
// zero and ready poses, and, with the arm's motor map, the joint limits and the follower gains
// against the motors' MIT ranges.
#include <cstdio>
#include <string>

namespace cosmik::cli {

struct CheckRobotArgs {
  std::string robot;      ///< a robot YAML, or a shipped robot's name
  std::string arm_yaml;   ///< an arm driver config (its `arm` map), or empty: motors not checked
  double coverage_tolerance_m = 1e-3;  ///< a hull point this far outside its capsules is uncovered. [m]
  /// The follower gains run on the motors (cosmikd torque_loop.pd_location: motor): each must fit
  /// the motor's MIT kp / kd field. Otherwise a gain beyond it is only reported.
  bool pd_on_motors = false;
};

/// Prints the report to `out`; returns 0 when every check passes, 1 when the description is
/// refused (the reason, naming the field, on `err`).
int checkRobot(const CheckRobotArgs& args, std::FILE* out, std::FILE* err);

}  // namespace cosmik::cli
