#pragma once
// Clearance of the naive paths from start to each goal: the straight line in joint space
// (to an IK solution of the goal) and the straight line of the TCP in Cartesian space (IK
// along the way). Negative means the obstacles stand across the path and avoidance is needed.
#include "planner/model/robot_description.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct StraightLineClearance {
  double joint_space_m = 0.0;  ///< min clearance along the joint-space interpolation. [m]
  double cartesian_m = 0.0;    ///< min clearance along the Cartesian interpolation. [m]
  bool cartesian_complete = true;  ///< false when IK failed somewhere along the Cartesian line
};

/// Moving obstacles are taken every 50 ms until their last keyframe: the least clearance to any.
StraightLineClearance straightLineClearance(const Scenario& scenario, const model::RobotDescription& robot);

}  // namespace cosmik::bench
