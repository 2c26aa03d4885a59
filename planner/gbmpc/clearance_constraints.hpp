#pragma once
// The distance constraints of one configuration: every robot capsule against every obstacle, then
// the robot's self pairs -- the pairs the MPPI planner's CollisionSet checks -- each as an exact
// (double) clearance with its gradient in q. The gradient of a clearance is the unit direction
// that separates the witness points times their point Jacobians: moving the robot's witness
// along that direction is the fastest way out (for a capsule, any point on the line through the
// witness along the normal has the same projected velocity, so the witness itself will do).
#include <vector>

#include <Eigen/Geometry>

#include "planner/gbmpc/body_jacobians.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::gbmpc {

class ClearanceConstraints {
 public:
  explicit ClearanceConstraints(const model::RobotDescription& robot);

  /// The obstacles (world frame); the moving capsules are placed where the scene says they are at
  /// each evaluation's time (mppi::Scene::capsuleAt).
  void setScene(const mppi::Scene& scene);

  /// robot capsules x (capsules + spheres + boxes) + self pairs.
  [[nodiscard]] int pairCount() const;
  /// robot capsules x (capsules + spheres + boxes): the first pairs of evaluate's output.
  [[nodiscard]] int scenePairCount() const;

  /// clearance_m[p] of every pair p, robot posed by X_world_body, t_s after the plan's start
  /// (where the moving capsules are). With `jacobians` (updated at the same X_world_body) also
  /// grad[p * dof + j] = d clearance_m[p] / d q_j. [m], [m/rad]
  void evaluate(const std::vector<Eigen::Isometry3d>& X_world_body, double t_s, double* clearance_m,
                const BodyJacobians* jacobians, double* grad);

 private:
  const model::RobotDescription& robot_;
  mppi::Scene scene_;
  std::vector<geometry::Capsule> capsules_world_;  ///< robot capsules, robot.capsules order
  std::vector<geometry::Capsule> obstacles_now_;   ///< scene capsules at the evaluation's time
};

}  // namespace cosmik::gbmpc
