#pragma once
// Damped least-squares inverse kinematics of the TCP, used to resolve scenario poses and to
// build straight-line reference paths. Not on any real-time path.
#include <optional>

#include <Eigen/Geometry>

#include "planner/model/robot_description.hpp"

namespace cosmik::bench {

struct IkTarget {
  Eigen::Vector3d p_world_tcp = Eigen::Vector3d::Zero();
  std::optional<Eigen::Quaterniond> R_world_tcp;
};

/// Joint positions that put the TCP on `target`, starting from q_seed and staying inside the
/// joint limits; nullopt when no solution within 1 mm / 1 mrad was found.
std::optional<Eigen::VectorXd> solveIk(const model::RobotDescription& robot, const IkTarget& target,
                                       const Eigen::VectorXd& q_seed, int max_iterations = 500);

}  // namespace cosmik::bench
