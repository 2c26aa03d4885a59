#include "planner/gbmpc/body_jacobians.hpp"

#include <stdexcept>

#include "planner/model/kinematics.hpp"

namespace cosmik::gbmpc {

BodyJacobians::BodyJacobians(const model::RobotModel& model) : model_(model) {
  const std::size_t bodies = model.bodies.size();
  body_frame_.assign(bodies, -1);
  for (std::size_t f = 0; f < model.frames.size(); ++f) {
    const auto b = static_cast<std::size_t>(model.frames[f].body);
    if (body_frame_[b] < 0) body_frame_[b] = static_cast<int>(f);
  }
  for (std::size_t b = 0; b < bodies; ++b)
    if (body_frame_[b] < 0) throw std::invalid_argument("robot: body '" + model.bodies[b].name + "' has no frame");
  p_world_frame_.resize(bodies);
  J_world_.resize(bodies);
}

void BodyJacobians::update(const std::vector<Eigen::Isometry3d>& X_world_body) {
  for (std::size_t b = 0; b < body_frame_.size(); ++b) {
    const model::Frame& f = model_.frames[static_cast<std::size_t>(body_frame_[b])];
    p_world_frame_[b] = X_world_body[b] * f.X_body_frame.translation();
    model::frameJacobian(model_, X_world_body, body_frame_[b], J_world_[b]);
  }
}

void BodyJacobians::addDirectionalDerivative(int body, const Eigen::Vector3d& p_world, const Eigen::Vector3d& u_world,
                                             double sign, double* grad) const {
  const auto b = static_cast<std::size_t>(body);
  // v(p) = v_frame + omega x (p - p_frame), so u . v(p) = u . v_frame + ((p - p_frame) x u) . omega.
  const Eigen::Vector3d lever = (p_world - p_world_frame_[b]).cross(u_world);
  const auto& J = J_world_[b];
  for (int j = 0; j < model_.dof(); ++j)
    grad[j] += sign * (u_world.dot(J.block<3, 1>(0, j)) + lever.dot(J.block<3, 1>(3, j)));
}

}  // namespace cosmik::gbmpc
