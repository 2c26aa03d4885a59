#include "planner/mppi/clearance_probe.hpp"

#include <algorithm>

#include "planner/geometry/capsule_box.hpp"
#include "planner/geometry/capsule_capsule.hpp"
#include "planner/geometry/capsule_sphere.hpp"
#include "planner/model/kinematics.hpp"

namespace cosmik::mppi {

Clearance ClearanceProbe::evaluate(const Eigen::VectorXd& q_rad, const mppi::Scene& scene) {
  model::forwardKinematics(robot_.model, q_rad, X_world_body_);
  X_world_tcp_ = model::framePose(robot_.model, X_world_body_, robot_.tcp_frame);
  model::placeCapsules(robot_, X_world_body_, capsules_world_);
  Clearance out;
  capsule_scene_m_.assign(capsules_world_.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < capsules_world_.size(); ++i) {
    const geometry::Capsule& c = capsules_world_[i];
    double& least = capsule_scene_m_[i];
    for (const auto& o : scene.capsules) least = std::min(least, geometry::capsuleCapsule(c, o).clearance());
    for (const auto& o : scene.spheres) least = std::min(least, geometry::capsuleSphere(c, o).clearance());
    for (const auto& o : scene.boxes) least = std::min(least, geometry::capsuleBox(c, o).clearance());
    out.scene_m = std::min(out.scene_m, least);
  }
  for (const auto& [a, b] : robot_.self_pairs)
    out.self_m = std::min(out.self_m, geometry::capsuleCapsule(capsules_world_[a], capsules_world_[b]).clearance());
  return out;
}

}  // namespace cosmik::mppi
