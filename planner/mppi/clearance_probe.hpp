#pragma once
// Exact (double) clearance of the robot's capsules to a scene and to each other at one
// configuration. The benchmark's collision verdicts and the measured clearance the daemon and
// the demo report come from here, not from the planner's float kernels.
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "planner/model/robot_description.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::mppi {

struct Clearance {
  double scene_m = std::numeric_limits<double>::infinity();  ///< smallest robot-obstacle clearance. [m]
  double self_m = std::numeric_limits<double>::infinity();   ///< smallest self-pair clearance. [m]
};

class ClearanceProbe {
 public:
  explicit ClearanceProbe(const model::RobotDescription& robot) : robot_(robot) {}

  Clearance evaluate(const Eigen::VectorXd& q_rad, const mppi::Scene& scene);

  /// TCP pose of the last evaluate().
  [[nodiscard]] const Eigen::Isometry3d& X_world_tcp() const { return X_world_tcp_; }
  /// Robot capsules in world of the last evaluate(), in robot.capsules order.
  [[nodiscard]] const std::vector<geometry::Capsule>& robotCapsulesWorld() const { return capsules_world_; }
  /// Each robot capsule's smallest clearance to the scene in the last evaluate(), in
  /// robot.capsules order (+inf: no obstacle). [m]
  [[nodiscard]] const std::vector<double>& robotCapsuleClearances() const { return capsule_scene_m_; }

 private:
  const model::RobotDescription& robot_;
  std::vector<Eigen::Isometry3d> X_world_body_;
  std::vector<geometry::Capsule> capsules_world_;
  std::vector<double> capsule_scene_m_;
  Eigen::Isometry3d X_world_tcp_ = Eigen::Isometry3d::Identity();
};

}  // namespace cosmik::mppi
