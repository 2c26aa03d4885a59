#include "tools/bench/straight_line.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "planner/model/kinematics.hpp"
#include "planner/mppi/clearance_probe.hpp"
#include "tools/bench/inverse_kinematics.hpp"

namespace cosmik::bench {

StraightLineClearance straightLineClearance(const Scenario& scenario, const model::RobotDescription& robot) {
  constexpr int kSamples = 200;
  // Moving obstacles are taken every 50 ms until they rest: the path is blocked if it is at some
  // moment.
  double t_rest = 0.0;
  for (const auto& m : scenario.moving_capsules) t_rest = std::max(t_rest, m.keyframes.back().t_s);
  std::vector<mppi::Scene> scenes;
  for (int k = 0; k * 0.05 <= t_rest + 1e-9; ++k) scenes.push_back(scenario.sceneAt(k * 0.05));
  mppi::ClearanceProbe probe(robot);
  const auto clearance = [&](const Eigen::VectorXd& q) {
    double c = std::numeric_limits<double>::infinity();
    for (const mppi::Scene& scene : scenes) c = std::min(c, probe.evaluate(q, scene).scene_m);
    return c;
  };
  StraightLineClearance out;
  out.joint_space_m = out.cartesian_m = out.goals_m = out.goals_to_last_rest_m = std::numeric_limits<double>::infinity();
  mppi::Scene last_rest;  // the moving obstacles only, after their last keyframe
  for (const auto& m : scenario.moving_capsules) last_rest.capsules.push_back(m.at(t_rest));
  // The robot capsule nearest the scene in the probe's last evaluation.
  const auto nearestCapsule = [&] {
    const std::vector<double>& c = probe.robotCapsuleClearances();
    const auto i = static_cast<std::size_t>(std::min_element(c.begin(), c.end()) - c.begin());
    return i < robot.capsules.size() ? robot.capsules[i].name : std::string();
  };
  out.start_m = probe.evaluate(scenario.start_q_rad, scenario.sceneAt(0.0)).scene_m;
  out.start_capsule = nearestCapsule();
  out.start_held_m = std::numeric_limits<double>::infinity();
  for (const mppi::Scene& scene : scenes) {
    const double c = probe.evaluate(scenario.start_q_rad, scene).scene_m;
    if (c < out.start_held_m) {
      out.start_held_m = c;
      out.start_held_capsule = nearestCapsule();
    }
  }

  Eigen::VectorXd q_from = scenario.start_q_rad;
  std::vector<Eigen::Isometry3d> X;
  for (const auto& goal : scenario.goals) {
    model::forwardKinematics(robot.model, q_from, X);
    const Eigen::Isometry3d X_from = model::framePose(robot.model, X, robot.tcp_frame);
    // Joint space.
    const auto q_goal = solveIk(robot, {goal.p_world_tcp, goal.R_world_tcp}, q_from);
    const Eigen::VectorXd q_to = q_goal.value_or(q_from);
    if (q_goal) {
      const double c = probe.evaluate(*q_goal, scenario.static_scene).scene_m;
      if (c < out.goals_m) {
        out.goals_m = c;
        out.goals_capsule = nearestCapsule();
      }
      if (!last_rest.capsules.empty()) {
        const double r = probe.evaluate(*q_goal, last_rest).scene_m;
        if (r < out.goals_to_last_rest_m) {
          out.goals_to_last_rest_m = r;
          out.goals_to_last_rest_capsule = nearestCapsule();
        }
      }
    }
    for (int s = 0; s <= kSamples; ++s) {
      const double u = static_cast<double>(s) / kSamples;
      out.joint_space_m = std::min(out.joint_space_m, clearance((1 - u) * q_from + u * q_to));
    }
    // Cartesian: TCP moves on the segment, orientation slerps (or stays when the goal has none).
    const Eigen::Quaterniond R_from(X_from.linear());
    const Eigen::Quaterniond R_to = goal.R_world_tcp.value_or(R_from);
    Eigen::VectorXd q = q_from;
    for (int s = 0; s <= kSamples; ++s) {
      const double u = static_cast<double>(s) / kSamples;
      const IkTarget target{(1 - u) * X_from.translation() + u * goal.p_world_tcp, R_from.slerp(u, R_to)};
      const auto qs = solveIk(robot, target, q, 100);
      if (!qs) {
        out.cartesian_complete = false;
        continue;
      }
      q = *qs;
      out.cartesian_m = std::min(out.cartesian_m, clearance(q));
    }
    q_from = q_to;
  }
  return out;
}

}  // namespace cosmik::bench
