#include "tools/viz/robot_view.hpp"

#include <algorithm>
#include <limits>

#include "planner/geometry/capsule_box.hpp"
#include "planner/geometry/capsule_capsule.hpp"
#include "planner/geometry/capsule_sphere.hpp"
#include "planner/model/kinematics.hpp"

namespace cosmik::viz {

const std::vector<PlacedCapsule>& RobotView::place(const Eigen::VectorXd& q_rad, const mppi::Scene& obstacles) {
  model::forwardKinematics(robot_.model, q_rad, X_world_body_);
  model::placeCapsules(robot_, X_world_body_, capsules_world_);
  placed_.resize(capsules_world_.size());
  for (std::size_t i = 0; i < capsules_world_.size(); ++i) {
    const geometry::Capsule& c = capsules_world_[i];
    double clearance_m = std::numeric_limits<double>::infinity();
    for (const auto& o : obstacles.capsules) clearance_m = std::min(clearance_m, geometry::capsuleCapsule(c, o).clearance());
    for (const auto& o : obstacles.spheres) clearance_m = std::min(clearance_m, geometry::capsuleSphere(c, o).clearance());
    for (const auto& o : obstacles.boxes) clearance_m = std::min(clearance_m, geometry::capsuleBox(c, o).clearance());
    placed_[i] = {c, clearance_m};
  }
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
