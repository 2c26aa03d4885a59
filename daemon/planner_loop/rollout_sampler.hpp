#pragma once
// Picks a handful of an MPPI step's rollouts for viewers and turns them into TCP paths: the
// highest-weight ones, then the lowest-survival ones (so terminations show), each re-integrated
// from the step's start state with the rollouts' double integrator (q' = q + v dt + a dt^2/2,
// v' = v + a dt) over their applied controls, the TCP from the model's kinematics. Reads the
// planner only; its scratch is sized in the constructor, so sample() does not allocate.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "daemon/planner_loop/rollout_sample.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::daemon {

class RolloutSampler {
 public:
  /// Of the rollouts published, this many are the highest-weight ones.
  static constexpr int kBestRollouts = 10;

  /// Keeps a reference to `robot`; `max_samples` bounds the planner's rollouts per step.
  RolloutSampler(const model::RobotDescription& robot, int max_samples);

  /// The last step of `planner`, which started from `x0`, into `out` (all but plan_sequence and
  /// state_ns).
  void sample(const mppi::MppiPlanner& planner, const mppi::JointState& x0, RolloutSample& out);

 private:
  /// Picks rollouts of the last step into order_[0, n); returns n.
  int pick(const mppi::MppiPlanner& planner);

  const model::RobotDescription& robot_;
  std::vector<int> order_;  ///< rollout indices, [max_samples]
  Eigen::VectorXd q_rad_, v_rad_s_;
  std::vector<Eigen::Isometry3d> X_world_body_;
};

}  // namespace cosmik::daemon
