#pragma once
// How well a robot's capsules cover its collision meshes: every hull point of a link
// (collision_hulls.hpp) must lie inside one of the capsules on that link's body. A point outside
// is a part of the arm the planner and the safety layer cannot see.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planner/model/collision_hulls.hpp"
#include "planner/model/robot_description.hpp"

namespace cosmik::model {

struct LinkCoverage {
  std::string link;
  int points = 0;                 ///< hull points checked
  int outside = 0;                ///< of those, how many lie outside every capsule of the body
  double worst_outside_m = 0.0;   ///< largest distance of a point outside its capsules (<= 0: all inside). [m]
  Eigen::Vector3d worst_point_body = Eigen::Vector3d::Zero();  ///< that point, body frame [m]
  double capsule_volume_m3 = 0.0; ///< summed volume of the body's capsules (overlaps counted twice). [m^3]
};

/// Coverage of each hull, in `hulls` order. A point counts as outside when it is more than
/// `tolerance_m` beyond the surface of every capsule on its body.
std::vector<LinkCoverage> capsuleCoverage(const RobotDescription& robot, const std::vector<LinkHull>& hulls,
                                          double tolerance_m);

/// Throws ModelError "capsules: link '<link>' is not covered: <n> of <m> hull points outside its
/// capsules, up to <d> mm (worst at x, y, z in the link's body frame)" for the first link with a
/// point outside (one with no capsule at all says so).
void requireCoverage(const std::vector<LinkCoverage>& coverage);

}  // namespace cosmik::model
