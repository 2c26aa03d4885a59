#include "tools/bench/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>

#include "daemon/inputs/human_feed.hpp"
#include "daemon/planner_loop/mppi_joint_planner.hpp"
#include "daemon/planner_loop/planner_loop.hpp"
#include "daemon/torque_loop/torque_loop.hpp"
#include "drivers/sim/sim_arm_io.hpp"
#include "planner/mppi/clearance_probe.hpp"

namespace cosmik::bench {
namespace {

using Clock = std::chrono::steady_clock;
/// The controller's clock starts at 1 s: a time of 0 marks "never received" in the input frames.
constexpr std::int64_t kT0Ns = 1'000'000'000;

std::array<double, 3> arr(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// The scenario's static obstacles as a scene_t would bring them.
daemon::SceneFrame sceneFrame(const Scenario& s, std::int64_t receive_ns) {
  const mppi::Scene& scene = s.static_scene;
  if (scene.capsules.size() > daemon::kMaxSceneCapsules || scene.spheres.size() > daemon::kMaxSceneSpheres ||
      scene.boxes.size() > daemon::kMaxSceneBoxes)
    throw std::invalid_argument(s.source_path + ": scene: more obstacles than a scene holds (" +
                                std::to_string(daemon::kMaxSceneCapsules) + " capsules, " +
                                std::to_string(daemon::kMaxSceneSpheres) + " spheres, " +
                                std::to_string(daemon::kMaxSceneBoxes) + " boxes)");
  daemon::SceneFrame f;
  f.sequence = 1;
  f.receive_ns = receive_ns;
  f.n_capsules = static_cast<int>(scene.capsules.size());
  f.n_spheres = static_cast<int>(scene.spheres.size());
  f.n_boxes = static_cast<int>(scene.boxes.size());
  for (std::size_t i = 0; i < scene.capsules.size(); ++i)
    f.capsules[i] = {arr(scene.capsules[i].p0), arr(scene.capsules[i].p1), scene.capsules[i].radius, 0};
  for (std::size_t i = 0; i < scene.spheres.size(); ++i) f.spheres[i] = {arr(scene.spheres[i].center), scene.spheres[i].radius};
  for (std::size_t i = 0; i < scene.boxes.size(); ++i) {
    const geometry::Box& b = scene.boxes[i];
    const Eigen::Quaterniond q(b.X_frame_box.linear());
    f.boxes[i] = {arr(b.X_frame_box.translation()), {q.w(), q.x(), q.y(), q.z()}, arr(b.half_extents)};
  }
  return f;
}

/// Goal `index` as a goal_t would bring it; its id is index + 1.
daemon::GoalFrame goalFrame(const Scenario& s, std::size_t index, std::int64_t receive_ns) {
  const ScenarioGoal& g = s.goals[index];
  if (!g.R_world_tcp)
    throw std::invalid_argument(s.source_path + ": goals[" + std::to_string(index) +
                                "]: needs an orientation (cosmikd's goals are TCP poses)");
  daemon::GoalFrame f;
  f.goal_id = static_cast<std::int64_t>(index) + 1;
  f.receive_ns = receive_ns;
  f.p_world_tcp_m = arr(g.p_world_tcp);
  const Eigen::Quaterniond& q = *g.R_world_tcp;
  f.quat_world_tcp_wxyz = {q.w(), q.x(), q.y(), q.z()};
  f.position_tolerance_m = g.tolerance_m;
  f.orientation_tolerance_rad = g.tolerance_rad;
  return f;
}

struct GoalError {
  double position_m = 0.0;
  double rotation_rad = 0.0;
};

GoalError goalError(const Eigen::Isometry3d& X_world_tcp, const ScenarioGoal& g) {
  return {(X_world_tcp.translation() - g.p_world_tcp).norm(),
          Eigen::AngleAxisd(g.R_world_tcp->toRotationMatrix().transpose() * X_world_tcp.linear()).angle()};
}

/// One planner iteration's output on its way to the torque loop.
struct InFlight {
  bool pending = false;            ///< an iteration's output is on its way
  bool has_command = false;        ///< the iteration made a new command
  daemon::PlannerCommand command;
  std::int64_t beat_ns = 0;        ///< the heartbeat it beat
  std::int64_t arrives_ns = 0;
};

class TrajectoryCsv {
 public:
  TrajectoryCsv(const std::string& path, int dof) : dof_(dof) {
    if (path.empty()) return;
    out_.open(path);
    if (!out_) throw std::runtime_error("cannot write " + path);
    out_ << "t_s";
    for (const char* f : {"q", "v", "tau"})
      for (int j = 0; j < dof; ++j) out_ << ',' << f << j + 1;
    out_ << ",tcp_x,tcp_y,tcp_z,min_clearance_m,min_self_clearance_m,goal_index,mode,speed_scale\n";
    out_ << std::setprecision(9);
  }
  void row(double t_s, const sim::MujocoArm& plant, const Eigen::Vector3d& p_tcp, const mppi::Clearance& c,
           std::size_t goal_index, const daemon::TelemetrySample& cycle) {
    if (!out_.is_open()) return;
    out_ << t_s;
    for (int j = 0; j < dof_; ++j) out_ << ',' << plant.q()[j];
    for (int j = 0; j < dof_; ++j) out_ << ',' << plant.v()[j];
    for (int j = 0; j < dof_; ++j) out_ << ',' << plant.appliedTorque()[j];
    out_ << ',' << p_tcp.x() << ',' << p_tcp.y() << ',' << p_tcp.z() << ',' << c.scene_m << ',' << c.self_m << ','
         << goal_index << ',' << daemon::toString(cycle.mode) << ',' << cycle.safety.speed_scale << '\n';
  }

 private:
  int dof_;
  std::ofstream out_;
};

}  // namespace

EpisodeResult runEpisode(const Scenario& scenario, const EpisodeOptions& options) {
  const auto wall_start = Clock::now();
  daemon::DaemonConfig config = options.daemon;  // the planner loop keeps a reference to it
  if (options.fixed_latency_s) config.sample_budget.min_samples = config.planner.samples;
  if (options.gbmpc) {
    // The torque loop takes a planner silent for heartbeat_timeout (100 ms) for a lost one, and
    // a plan older than max_plan_age (250 ms) for a stale one, and stops the arm. GB-MPC's solves
    // take longer, and a plan is followed until the next one is out, up to two solves later: the
    // watchdogs wait for two of the longest solves (a cold one overruns its cap by Ipopt's set-up)
    // plus a planning period each instead. MPPI keeps the daemon's settings.
    const auto longest_ns = std::chrono::nanoseconds(
        std::llround(2.0 * (options.gbmpc->max_solve_time_s + config.planner.dt_s) * 1e9));
    config.torque_loop.heartbeat_timeout = std::max(config.torque_loop.heartbeat_timeout, longest_ns);
    if (config.torque_loop.max_plan_age.count() > 0)
      config.torque_loop.max_plan_age = std::max(config.torque_loop.max_plan_age, longest_ns);
  }
  const model::RobotDescription& robot = config.robot;
  const std::int64_t period_ns = config.torque_loop.period.count();
  const auto plan_period_ns = static_cast<std::int64_t>(std::llround(config.planner.dt_s * 1e9));
  sim::MujocoArm plant(robot.urdf_path, robot.model, options.plant);
  if (std::llround(plant.timestep_s() * 1e9) != period_ns)
    throw std::invalid_argument("plant timestep " + std::to_string(plant.timestep_s()) +
                                " s differs from the torque loop's period");
  plant.reset(scenario.start_q_rad);
  sim::SimArmIo arm(plant);

  // The planner's and the torque loop's ends of the link: the episode carries each iteration's
  // output across after its latency, and the measured state back at once.
  auto planner_end = std::make_unique<daemon::PlannerLink>();
  auto loop_end = std::make_unique<daemon::PlannerLink>();
  auto humans = std::make_unique<daemon::HumanFeed>();
  auto scenes = std::make_unique<rt::TripleBuffer<daemon::SceneFrame>>();
  auto goals = std::make_unique<rt::TripleBuffer<daemon::GoalFrame>>();
  auto reports = std::make_unique<rt::TripleBuffer<daemon::PlanReport>>();
  auto telemetry = std::make_unique<daemon::TelemetryRing>();
  daemon::TorqueLoop loop(robot, config.gains, config.torque_loop, {arm, *loop_end, humans->to_torque_loop, *telemetry});
  std::unique_ptr<daemon::JointPlanner> joint_planner;
  const GbmpcJointPlanner* gbmpc = nullptr;
  if (options.gbmpc) {
    auto g = std::make_unique<GbmpcJointPlanner>(config, *options.gbmpc);
    gbmpc = g.get();
    joint_planner = std::move(g);
  } else {
    joint_planner = std::make_unique<daemon::MppiJointPlanner>(config);
  }
  daemon::PlannerLoop planner(config, {*planner_end, humans->to_planner, *scenes, *goals, *reports},
                              std::move(joint_planner));
  EstimatorFeed estimator(scenario, options.estimator, kT0Ns);
  mppi::ClearanceProbe probe(robot);
  TrajectoryCsv csv(options.trajectory_csv, robot.model.dof());

  scenes->writeFromWriter(sceneFrame(scenario, kT0Ns));
  std::size_t goal_index = 0;
  goals->writeFromWriter(goalFrame(scenario, goal_index, kT0Ns));

  EpisodeResult r;
  r.goals_total = static_cast<int>(scenario.goals.size());
  double min_scene = std::numeric_limits<double>::infinity();
  double min_self = std::numeric_limits<double>::infinity();
  Eigen::VectorXd tau_prev = Eigen::VectorXd::Zero(robot.model.dof());
  bool all_reached = false;
  InFlight in_flight;
  std::int64_t next_plan_ns = kT0Ns;
  daemon::TelemetrySample drained;  // the LCM thread's share of the telemetry, unused here
  mppi::Scene truth = scenario.sceneAt(0.0);  // re-evaluated per step only when obstacles move
  const long steps = std::lround(scenario.episode_s * 1e9 / static_cast<double>(period_ns));
  long i = 0;
  for (; i < steps && !all_reached; ++i) {
    const std::int64_t t_ns = kT0Ns + i * period_ns;
    if (const daemon::HumanFrame* h = estimator.arrivedBy(t_ns)) humans->publish(*h);
    if (in_flight.pending && t_ns >= in_flight.arrives_ns) {
      if (in_flight.has_command) loop_end->commands.writeFromWriter(in_flight.command);
      loop_end->heartbeat.beatFromPlanner(in_flight.beat_ns);
      in_flight.pending = false;
    }

    loop.cycle(t_ns);
    while (telemetry->tryPop(drained)) {
    }
    if (const daemon::RobotStateSample* s = loop_end->states.tryReadFromReader()) planner_end->states.writeFromWriter(*s);

    // The planner thread: an iteration every planning period, the next only once the previous
    // one's output is out.
    if (!in_flight.pending && t_ns >= next_plan_ns) {
      const auto t0 = Clock::now();
      planner.iterate(t_ns);
      const double compute_s = std::chrono::duration<double>(Clock::now() - t0).count();
      const daemon::PlanReport& report = reports->readFromReader();
      if (report.planned) r.plan_ms.push_back(compute_s * 1e3);
      r.contact_brakes = report.contact_brakes;
      in_flight.pending = true;
      const daemon::PlannerCommand* command = planner_end->commands.tryReadFromReader();
      in_flight.has_command = command != nullptr;
      if (command != nullptr) in_flight.command = *command;
      in_flight.beat_ns = planner_end->heartbeat.lastBeatNs();
      const double latency_periods = options.fixed_latency_s.value_or(compute_s) * 1e9 / static_cast<double>(period_ns);
      in_flight.arrives_ns = t_ns + std::max(1L, static_cast<long>(std::ceil(latency_periods - 1e-9))) * period_ns;
      next_plan_ns = std::max(next_plan_ns + plan_period_ns, in_flight.arrives_ns);
      // The operator's side: the next goal once the daemon reports this one reached.
      if (report.goal_state == daemon::GoalState::kReached &&
          report.goal_id == static_cast<std::int64_t>(goal_index) + 1) {
        ++r.goals_reached;
        if (goal_index + 1 < scenario.goals.size()) {
          ++goal_index;
          goals->writeFromWriter(goalFrame(scenario, goal_index, t_ns));
        } else {
          all_reached = true;
        }
      }
    }

    // The truth after this cycle's plant step.
    const double t_after_s = static_cast<double>(i + 1) * static_cast<double>(period_ns) * 1e-9;
    if (scenario.hasMovingObstacles()) truth = scenario.sceneAt(t_after_s);
    const mppi::Clearance c = probe.evaluate(plant.q(), truth);
    min_scene = std::min(min_scene, c.scene_m);
    min_self = std::min(min_self, c.self_m);
    // The plant applies each command one cycle late: its first applied torque is the zero it
    // starts with, and the step from there to the first command (gravity) is no motion's.
    if (i >= 2) r.smoothness += (plant.appliedTorque() - tau_prev).squaredNorm();
    tau_prev = plant.appliedTorque();
    const daemon::TelemetrySample& cycle = loop.lastSample();
    csv.row(t_after_s, plant, probe.X_world_tcp().translation(), c, goal_index, cycle);
    r.speed_scaled_cycles = cycle.counters.scaled_cycles;
    if (cycle.fault_reason != daemon::FaultReason::kNone) {
      r.fault = daemon::toString(cycle.fault_reason);
      ++i;
      break;
    }
  }
  const GoalError err = goalError(probe.X_world_tcp(), scenario.goals[goal_index]);
  const ScenarioGoal& last = scenario.goals[goal_index];
  r.collided = min_scene < 0.0;
  r.self_collided = min_self < 0.0;
  r.min_dist_cm = std::isfinite(min_scene) ? min_scene * 100.0 : std::numeric_limits<double>::quiet_NaN();
  r.min_self_dist_cm = min_self * 100.0;
  r.dist_to_target_cm = err.position_m * 100.0;
  r.orientation_error_rad = err.rotation_rad;
  r.success = all_reached && err.position_m <= last.tolerance_m && err.rotation_rad <= last.tolerance_rad &&
              !r.collided && !r.self_collided && r.fault.empty();
  r.episode_s = static_cast<double>(i) * static_cast<double>(period_ns) * 1e-9;
  r.torque_clamps = static_cast<int>(plant.clampCount());
  const daemon::LoopCounters& counters = loop.lastSample().counters;
  r.loop_stops = counters.stale_plans + counters.heartbeat_losses;
  if (gbmpc != nullptr) r.gbmpc = gbmpc->tally();
  r.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return r;
}

}  // namespace cosmik::bench
