#include "tools/viz/robot_view.hpp"

#include "planner/model/kinematics.hpp"

namespace cosmik::viz {

const std::vector<PlacedCapsule>& RobotView::place(const Eigen::VectorXd& q_rad, const mppi::Scene& obstacles) {
  probe_.evaluate(q_rad, obstacles);
  const std::vector<geometry::Capsule>& capsules = probe_.robotCapsulesWorld();
  placed_.resize(capsules.size());
  for (std::size_t i = 0; i < capsules.size(); ++i) placed_[i] = {capsules[i], probe_.robotCapsuleClearances()[i]};
  return placed_;
}

Eigen::Vector3d RobotView::p_world_tcp(const Eigen::VectorXd& q_rad) { return X_world_tcp(q_rad).translation(); }

Eigen::Isometry3d RobotView::X_world_tcp(const Eigen::VectorXd& q_rad) {
  model::forwardKinematics(robot_.model, q_rad, X_world_body_);
  return model::framePose(robot_.model, X_world_body_, robot_.tcp_frame);
}

double RobotView::tcpSpeed(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& v_rad_s) {
  model::forwardKinematics(robot_.model, q_rad, X_world_body_);
  model::frameJacobian(robot_.model, X_world_body_, robot_.tcp_frame, J_world_tcp_);
  return (J_world_tcp_.topRows<3>() * v_rad_s).norm();
}

}  // namespace cosmik::viz
