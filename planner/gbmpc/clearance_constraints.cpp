#include "planner/gbmpc/clearance_constraints.hpp"

#include <algorithm>

#include "planner/geometry/capsule_box.hpp"
#include "planner/geometry/capsule_capsule.hpp"

namespace cosmik::gbmpc {
namespace {

/// A signed distance's clearance and the unit direction u that increases it when shape A's
/// witness moves along u (B's along -u). Both witnesses are |d_sgn| apart: with clearance A's
/// lies on the far side of B's, in penetration on the near side, hence the sign.
struct Separation {
  double clearance_m = 0.0;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
};

Separation separation(const geometry::SignedDistance& sd) {
  Separation s;
  s.clearance_m = sd.clearance();
  const Eigen::Vector3d a_from_b = sd.p_a - sd.p_b;
  const double n = a_from_b.norm();
  // Exactly touching: no direction (a measure-zero set, far below any safety margin).
  if (n > 1e-12) s.u = (s.clearance_m > 0.0 ? 1.0 : -1.0) * a_from_b / n;
  return s;
}

}  // namespace

ClearanceConstraints::ClearanceConstraints(const model::RobotDescription& robot) : robot_(robot) {}

void ClearanceConstraints::setScene(const mppi::Scene& scene) {
  scene_ = scene;
  obstacles_now_ = scene.capsules;
}

int ClearanceConstraints::scenePairCount() const { return static_cast<int>(robot_.capsules.size()) * scene_.size(); }

int ClearanceConstraints::pairCount() const { return scenePairCount() + static_cast<int>(robot_.self_pairs.size()); }

void ClearanceConstraints::evaluate(const std::vector<Eigen::Isometry3d>& X_world_body, double t_s, double* clearance_m,
                                    const BodyJacobians* jacobians, double* grad) {
  model::placeCapsules(robot_, X_world_body, capsules_world_);
  for (const mppi::MovingCapsule& m : scene_.moving)
    obstacles_now_[static_cast<std::size_t>(m.index)] = scene_.capsuleAt(m, t_s);
  const int dof = robot_.model.dof();
  if (grad != nullptr) std::fill(grad, grad + static_cast<std::ptrdiff_t>(pairCount()) * dof, 0.0);
  int p = 0;
  auto robotVsObstacle = [&](const geometry::SignedDistance& sd, std::size_t i) {
    const Separation s = separation(sd);
    clearance_m[p] = s.clearance_m;
    if (jacobians != nullptr)
      jacobians->addDirectionalDerivative(robot_.capsules[i].body, sd.p_a, s.u, 1.0,
                                          grad + static_cast<std::ptrdiff_t>(p) * dof);
    ++p;
  };
  const std::size_t n = capsules_world_.size();
  for (const geometry::Capsule& o : obstacles_now_)
    for (std::size_t i = 0; i < n; ++i) robotVsObstacle(geometry::capsuleCapsule(capsules_world_[i], o), i);
  for (const geometry::Sphere& o : scene_.spheres)
    for (std::size_t i = 0; i < n; ++i)
      robotVsObstacle(geometry::capsuleCapsule(capsules_world_[i], {o.center, o.center, o.radius}), i);
  for (const geometry::Box& o : scene_.boxes)
    for (std::size_t i = 0; i < n; ++i) robotVsObstacle(geometry::capsuleBox(capsules_world_[i], o), i);
  for (const auto& [a, b] : robot_.self_pairs) {
    const geometry::SignedDistance sd = geometry::capsuleCapsule(capsules_world_[static_cast<std::size_t>(a)],
                                                                 capsules_world_[static_cast<std::size_t>(b)]);
    const Separation s = separation(sd);
    clearance_m[p] = s.clearance_m;
    if (jacobians != nullptr) {
      double* g = grad + static_cast<std::ptrdiff_t>(p) * dof;
      jacobians->addDirectionalDerivative(robot_.capsules[static_cast<std::size_t>(a)].body, sd.p_a, s.u, 1.0, g);
      jacobians->addDirectionalDerivative(robot_.capsules[static_cast<std::size_t>(b)].body, sd.p_b, s.u, -1.0, g);
    }
    ++p;
  }
}

}  // namespace cosmik::gbmpc
