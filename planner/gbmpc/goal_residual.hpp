#pragma once
// The goal cost's residual in double precision: the SE(3) logarithm (rho, omega) of the TCP pose
// relative to the goal, which the MPPI goal critic weights as w_pos |rho|^2 + w_rot |omega|^2
// (planner/mppi/critics/goal_pose_cost.hpp); without a goal orientation rho is the plain
// position error (world frame) and omega is 0. Its Jacobian in q is taken by central
// differences of that logarithm: the closed form (the inverse right Jacobian of SE(3)) is long
// and easy to get wrong, and 2 dof extra TCP poses per stage cost little beside Ipopt's step.
#include <vector>

#include <Eigen/Geometry>

#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::gbmpc {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Jacobian6d = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// (rho [m], omega [rad]) of log(T_goal^-1 T_tcp), in the goal frame.
[[nodiscard]] Vector6d goalError(const mppi::Goal& goal, const Eigen::Isometry3d& X_world_tcp);

class GoalResidual {
 public:
  explicit GoalResidual(const model::RobotDescription& robot) : robot_(robot) {}

  void setGoal(const mppi::Goal& goal) { goal_ = goal; }

  /// The error at the TCP pose of X_world_body (a forwardKinematics result at q_rad); with
  /// `J` also d error / dq (6 x dof).
  Vector6d evaluate(const Eigen::VectorXd& q_rad, const std::vector<Eigen::Isometry3d>& X_world_body, Jacobian6d* J);

 private:
  const model::RobotDescription& robot_;
  mppi::Goal goal_;
  Eigen::VectorXd q_step_;
  std::vector<Eigen::Isometry3d> X_step_;
};

}  // namespace cosmik::gbmpc
