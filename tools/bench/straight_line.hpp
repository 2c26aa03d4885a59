#pragma once
// Clearance of the naive paths from start to each goal: the straight line in joint space
// (to an IK solution of the goal) and the straight line of the TCP in Cartesian space (IK
// along the way). Negative means the obstacles stand across the path and avoidance is needed.
// And the clearance at their ends, the start and each goal's IK configuration: a scenario whose
// end lies within the planner's margin does not fit the robot (its capsules, its IK branch).
#include <string>

#include "planner/model/robot_description.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct StraightLineClearance {
  double joint_space_m = 0.0;  ///< min clearance along the joint-space interpolation. [m]
  double cartesian_m = 0.0;    ///< min clearance along the Cartesian interpolation. [m]
  bool cartesian_complete = true;  ///< false when IK failed somewhere along the Cartesian line
  /// The start's clearance to the scene at t = 0 and the robot capsule that has it. [m]
  double start_m = 0.0;
  std::string start_capsule;
  /// The start's least clearance to the scene at any moment until the moving obstacles rest: an
  /// arm that waits where it starts stays at least this far from everything. [m]
  double start_held_m = 0.0;
  std::string start_held_capsule;
  /// The least clearance of the goals' IK configurations to the static scene (a moving obstacle
  /// may rest on a goal for a while) and the robot capsule that has it. [m]
  double goals_m = 0.0;
  std::string goals_capsule;
  /// The same to the moving obstacles where they rest for good, after their last keyframe (a
  /// person's limb): the daemon grows a person by how far they can have moved since the frame was
  /// captured, so a goal the limb rests nearer than the margin plus that cannot be held. Infinite
  /// without moving obstacles. [m]
  double goals_to_last_rest_m = 0.0;
  std::string goals_to_last_rest_capsule;
};

/// Moving obstacles are taken every 50 ms until their last keyframe: the least clearance to any.
StraightLineClearance straightLineClearance(const Scenario& scenario, const model::RobotDescription& robot);

}  // namespace cosmik::bench
