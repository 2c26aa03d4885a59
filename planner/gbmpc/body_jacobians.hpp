#pragma once
// Jacobians of points fixed on the robot's bodies, from one forwardKinematics result: what the
// distance constraints' gradients are made of (d clearance / dq = u^T J(p) at a witness point).
#include <vector>

#include <Eigen/Geometry>

#include "planner/model/robot_model.hpp"

namespace cosmik::gbmpc {

class BodyJacobians {
 public:
  /// Finds one frame on every body (model.frames holds every URDF link, so each body has one).
  /// Throws std::invalid_argument naming a body without a frame.
  explicit BodyJacobians(const model::RobotModel& model);

  /// The frame Jacobians of every body at the configuration X_world_body describes.
  void update(const std::vector<Eigen::Isometry3d>& X_world_body);

  /// grad += sign * u^T J_lin(p): how fast the point p_world fixed on `body` moves along the unit
  /// direction u_world per joint (1 x dof). [m/rad]
  void addDirectionalDerivative(int body, const Eigen::Vector3d& p_world, const Eigen::Vector3d& u_world, double sign,
                                double* grad) const;

 private:
  const model::RobotModel& model_;
  std::vector<int> body_frame_;                                    ///< [body] -> a frame on it
  std::vector<Eigen::Vector3d> p_world_frame_;                     ///< [body] that frame's origin. [m]
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> J_world_;  ///< [body] at that origin
};

}  // namespace cosmik::gbmpc
