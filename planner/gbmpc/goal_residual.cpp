#include "planner/gbmpc/goal_residual.hpp"

#include <cmath>

#include "planner/model/kinematics.hpp"

namespace cosmik::gbmpc {

Vector6d goalError(const mppi::Goal& goal, const Eigen::Isometry3d& X_world_tcp) {
  Vector6d e = Vector6d::Zero();
  const Eigen::Vector3d d_world = X_world_tcp.translation() - goal.p_world_tcp;
  if (!goal.R_world_tcp) {
    e.head<3>() = d_world;
    return e;
  }
  const Eigen::Matrix3d R_goal = goal.R_world_tcp->normalized().toRotationMatrix();
  const Eigen::Vector3d p = R_goal.transpose() * d_world;
  const Eigen::AngleAxisd aa(R_goal.transpose() * X_world_tcp.linear());
  const double theta = aa.angle();
  const Eigen::Vector3d w = theta * aa.axis();
  // rho = V^-1 p = p - w x p / 2 + c2 w x (w x p), c2 = (1 - theta sin / (2 (1 - cos))) / theta^2.
  const double t2 = theta * theta;
  const double c2 = theta > 1e-2 ? (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / t2
                                 : 1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 / 30240.0);
  const Eigen::Vector3d wxp = w.cross(p);
  e.head<3>() = p - 0.5 * wxp + c2 * w.cross(wxp);
  e.tail<3>() = w;
  return e;
}

Vector6d GoalResidual::evaluate(const Eigen::VectorXd& q_rad, const std::vector<Eigen::Isometry3d>& X_world_body,
                                Jacobian6d* J) {
  const Vector6d e = goalError(goal_, model::framePose(robot_.model, X_world_body, robot_.tcp_frame));
  if (J == nullptr) return e;
  const int dof = robot_.model.dof();
  if (J->cols() != dof) J->resize(6, dof);
  // Central differences: truncation ~h^2, rounding ~1e-16 / h, both near 1e-10 here.
  constexpr double h = 1e-5;
  q_step_ = q_rad;
  for (int j = 0; j < dof; ++j) {
    q_step_[j] = q_rad[j] + h;
    model::forwardKinematics(robot_.model, q_step_, X_step_);
    const Vector6d plus = goalError(goal_, model::framePose(robot_.model, X_step_, robot_.tcp_frame));
    q_step_[j] = q_rad[j] - h;
    model::forwardKinematics(robot_.model, q_step_, X_step_);
    const Vector6d minus = goalError(goal_, model::framePose(robot_.model, X_step_, robot_.tcp_frame));
    q_step_[j] = q_rad[j];
    J->col(j) = (plus - minus) / (2.0 * h);
  }
  return e;
}

}  // namespace cosmik::gbmpc
