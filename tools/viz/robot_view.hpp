#pragma once
// The arm as the page draws it, computed with the planner's own kinematics and exact geometry
// (planner/model, planner/geometry): the robot capsules in the world at a joint position, each
// with its clearance to the obstacles, the TCP position and the TCP's linear speed.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/model/robot_description.hpp"
#include "planner/mppi/clearance_probe.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::viz {

struct PlacedCapsule {
  geometry::Capsule capsule_world;  ///< endpoints in the world frame [m]
  double clearance_m = 0.0;         ///< to the nearest obstacle, < 0: penetration, +inf: none. [m]
};

class RobotView {
 public:
  explicit RobotView(const model::RobotDescription& robot) : robot_(robot), probe_(robot) {}

  /// Robot capsules at `q_rad`, in robot.capsules order, each with its clearance to `obstacles`
  /// (capsules as they are now, spheres and boxes).
  const std::vector<PlacedCapsule>& place(const Eigen::VectorXd& q_rad, const mppi::Scene& obstacles);

  /// TCP position in the world at `q_rad`. [m]
  Eigen::Vector3d p_world_tcp(const Eigen::VectorXd& q_rad);

  /// Linear speed of the TCP at `q_rad` moving at `v_rad_s`. [m/s]
  double tcpSpeed(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& v_rad_s);

  /// TCP pose of a joint-space goal `q_rad` (what the page draws for it).
  Eigen::Isometry3d X_world_tcp(const Eigen::VectorXd& q_rad);

  [[nodiscard]] int dof() const { return robot_.model.dof(); }

 private:
  const model::RobotDescription& robot_;
  mppi::ClearanceProbe probe_;  ///< the capsules and their clearances, as the daemon measures them
  std::vector<Eigen::Isometry3d> X_world_body_;
  std::vector<PlacedCapsule> placed_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_world_tcp_;
};

}  // namespace cosmik::viz
