#include "tools/bench/episode.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <optional>
#include <stdexcept>

#include "planner/mppi/mppi_planner.hpp"
#include "planner/mppi/clearance_probe.hpp"

namespace cosmik::bench {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPlantDt = 0.001;

/// A plan that holds q with zero velocity: what the follower runs before the first plan.
control::Plan holdPlan(const Eigen::VectorXd& q, double t_s, double dt_s, int stages) {
  control::Plan p;
  p.t_start_s = t_s;
  p.dt_s = dt_s;
  p.dof = static_cast<int>(q.size());
  p.stages = stages;
  for (int j = 0; j < p.dof; ++j) p.q0_rad[j] = q[j];
  return p;
}

mppi::Goal toPlannerGoal(const ScenarioGoal& g) { return {g.p_world_tcp, g.R_world_tcp}; }

struct GoalError {
  double position_m = 0.0;
  double rotation_rad = 0.0;
};

GoalError goalError(const Eigen::Isometry3d& X_world_tcp, const ScenarioGoal& g) {
  GoalError e;
  e.position_m = (X_world_tcp.translation() - g.p_world_tcp).norm();
  if (g.R_world_tcp)
    e.rotation_rad = Eigen::AngleAxisd(g.R_world_tcp->toRotationMatrix().transpose() * X_world_tcp.linear()).angle();
  return e;
}

bool within(const GoalError& e, const ScenarioGoal& g) {
  return e.position_m <= g.tolerance_m && (!g.R_world_tcp || e.rotation_rad <= g.tolerance_rad);
}

}  // namespace

EpisodeResult runEpisode(const Scenario& scenario, const model::RobotDescription& robot,
                         const EpisodeOptions& options) {
  const auto wall_start = Clock::now();
  const int n = robot.model.dof();
  sim::MujocoArm plant(robot.urdf_path, robot.model, options.plant);
  mppi::MppiPlanner planner(robot, options.planner);
  control::PlanFollower follower(robot.model, options.gains);
  mppi::ClearanceProbe probe(robot);

  std::ofstream csv;
  if (!options.trajectory_csv.empty()) {
    csv.open(options.trajectory_csv);
    if (!csv) throw std::runtime_error("cannot write " + options.trajectory_csv);
    csv << "t_s";
    for (const char* f : {"q", "v", "tau"})
      for (int j = 0; j < n; ++j) csv << ',' << f << j + 1;
    csv << ",tcp_x,tcp_y,tcp_z,min_clearance_m,min_self_clearance_m,goal_index\n";
    csv << std::setprecision(9);
  }

  plant.reset(scenario.start_q_rad);
  planner.reset();
  planner.setJointReference(scenario.start_q_rad);
  std::size_t goal_index = 0;
  planner.setGoal(toPlannerGoal(scenario.goals[goal_index]));

  const double period = options.planner.dt_s;
  control::Plan active = holdPlan(scenario.start_q_rad, 0.0, period, options.planner.horizon);
  std::optional<control::Plan> pending;
  double pending_at_s = 0.0;
  double next_plan_s = 0.0;

  EpisodeResult r;
  r.goals_total = static_cast<int>(scenario.goals.size());
  double min_scene = std::numeric_limits<double>::infinity();
  double min_self = std::numeric_limits<double>::infinity();
  Eigen::VectorXd tau_prev = Eigen::VectorXd::Zero(n);
  bool have_prev = false;
  double settled_since = -1.0;
  GoalError err;
  const long steps = std::lround(scenario.episode_s / kPlantDt);
  mppi::JointState x;
  mppi::Scene scene = scenario.sceneAt(0.0);  // the truth; re-evaluated per step only when obstacles move
  EstimatorView seen(scenario, options.estimator);
  long i = 0;
  for (; i < steps; ++i) {
    const double t = i * kPlantDt;
    if (pending && t + 1e-9 >= pending_at_s) {
      active = *pending;
      pending.reset();
    }
    // The planner starts its next step only once the previous plan is out (one planner thread).
    if (!pending && t + 1e-9 >= next_plan_s) {
      const control::StartState start = control::chooseStartState(active, t, plant.q(), plant.v(), options.replan);
      x.t_s = t;
      x.q_rad = start.q_rad;
      x.v_rad_s = start.v_rad_s;
      r.replans_from_measured += start.from_reference ? 0 : 1;
      if (const std::string e = planner.setScene(seen.sceneAt(t)); !e.empty())
        throw std::runtime_error(scenario.name + ": " + e);
      const auto t0 = Clock::now();
      const control::Plan& plan = planner.optimize(x);
      const double compute_s = std::chrono::duration<double>(Clock::now() - t0).count();
      r.plan_ms.push_back(compute_s * 1e3);
      pending = plan;
      // The plan reaches the torque loop on the first plant tick after it is ready.
      const double latency_s = options.fixed_latency_s.value_or(compute_s);
      pending_at_s = t + std::max(1.0, std::ceil(latency_s / kPlantDt - 1e-9)) * kPlantDt;
      next_plan_s = std::max(next_plan_s + period, pending_at_s);
    }
    const Eigen::VectorXd q = plant.q();
    const Eigen::VectorXd v = plant.v();
    const control::FollowerOutput& out = follower.compute(active, t, q, v);
    if (have_prev) r.smoothness += (out.tau_Nm - tau_prev).squaredNorm();
    tau_prev = out.tau_Nm;
    have_prev = true;
    plant.step(out.tau_Nm);

    const double t_next = (i + 1) * kPlantDt;
    if (scenario.hasMovingObstacles()) scene = scenario.sceneAt(t_next);
    const mppi::Clearance c = probe.evaluate(plant.q(), scene);
    min_scene = std::min(min_scene, c.scene_m);
    min_self = std::min(min_self, c.self_m);
    err = goalError(probe.X_world_tcp(), scenario.goals[goal_index]);
    if (csv) {
      csv << t_next;
      for (int j = 0; j < n; ++j) csv << ',' << plant.q()[j];
      for (int j = 0; j < n; ++j) csv << ',' << plant.v()[j];
      for (int j = 0; j < n; ++j) csv << ',' << out.tau_Nm[j];
      const Eigen::Vector3d p = probe.X_world_tcp().translation();
      csv << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << c.scene_m << ',' << c.self_m << ','
          << goal_index << '\n';
    }
    if (within(err, scenario.goals[goal_index]) &&
        (goal_index + 1 < scenario.goals.size() || plant.v().norm() < options.settle_speed_rad_s)) {
      if (goal_index + 1 < scenario.goals.size()) {
        ++r.goals_reached;
        ++goal_index;
        planner.setGoal(toPlannerGoal(scenario.goals[goal_index]));
        settled_since = -1.0;
      } else {
        if (settled_since < 0.0) settled_since = t_next;
        if (t_next - settled_since >= options.settle_s) {
          ++i;
          break;
        }
      }
    } else if (goal_index + 1 == scenario.goals.size()) {
      settled_since = -1.0;
    }
  }
  if (goal_index + 1 == scenario.goals.size() && within(err, scenario.goals[goal_index])) ++r.goals_reached;
  r.collided = min_scene < 0.0;
  r.self_collided = min_self < 0.0;
  r.min_dist_cm = std::isfinite(min_scene) ? min_scene * 100.0 : std::numeric_limits<double>::quiet_NaN();
  r.min_self_dist_cm = min_self * 100.0;
  r.dist_to_target_cm = err.position_m * 100.0;
  r.orientation_error_rad = err.rotation_rad;
  r.success = r.goals_reached == r.goals_total && !r.collided && !r.self_collided;
  r.episode_s = i * kPlantDt;
  r.torque_clamps = static_cast<int>(plant.clampCount());
  r.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return r;
}

}  // namespace cosmik::bench
