#pragma once
// A torque loop on the MuJoCo plant with a scripted planner, run in simulated time: cycles are
// run back to back, the loop's clock advances one period per cycle.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "daemon/torque_loop/torque_loop.hpp"
#include "drivers/sim/mujoco_arm.hpp"
#include "planner/model/robot_description.hpp"
#include "drivers/sim/sim_arm_io.hpp"

namespace cosmik::daemon::testing {

inline std::string urdfPath() { return std::string(COSMIK_SOURCE_DIR) + "/planner/robots/panda/panda.urdf"; }
inline std::string yamlPath() { return std::string(COSMIK_SOURCE_DIR) + "/planner/robots/panda/panda.yaml"; }

/// The gains of the robot of yamlPath() (its `follower_gains`).
inline const control::FollowerGains& robotGains() {
  static const control::FollowerGains gains = control::followerGains(model::loadRobotDescription(yamlPath()));
  return gains;
}

inline Eigen::VectorXd qReady() {
  Eigen::VectorXd q(7);
  q << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4;
  return q;
}

/// Joint reference of a scripted planner: position, velocity and acceleration at time t.
struct RefState {
  Eigen::VectorXd q, v, a;
};

class LoopRig {
 public:
  explicit LoopRig(const TorqueLoopConfig& config = {}, const Eigen::VectorXd& q0 = qReady(),
                   const sim::PlantConfig& plant = {})
      : desc(model::loadRobotDescription(yamlPath())),
        arm(urdfPath(), desc.model, plant),
        io((arm.reset(q0), arm)),
        link(std::make_unique<PlannerLink>()),
        humans(std::make_unique<rt::TripleBuffer<HumanFrame>>()),
        telemetry(std::make_unique<TelemetryRing>()),
        loop(desc, robotGains(), config, TorqueLoopPorts{io, *link, *humans, *telemetry}) {}

  [[nodiscard]] std::int64_t now() const { return t_ns; }
  [[nodiscard]] double nowS() const { return static_cast<double>(t_ns) * 1e-9; }

  /// Runs one cycle at the current time, drains telemetry into `last`, advances the clock.
  void cycle() {
    loop.cycle(now());
    while (telemetry->tryPop(last)) {
    }
    t_ns += period_ns;
  }

  void beat() { link->heartbeat.beatFromPlanner(now()); }

  /// Publishes a plan that starts at the current time from `ref(t)` and follows `ref`'s
  /// acceleration (sampled at stage midpoints) for `stages` stages of `dt_s`.
  template <class RefFn>
  void publishPlan(RefFn&& ref, int stages = 50, double dt_s = 0.02) {
    publishPlanFrom(ref, t_ns, nowS(), stages, dt_s);
  }

  /// Publishes a plan of `ref` in the loop's planned time, as the daemon's planner plans: `ref`
  /// taken as a function of planned time (RobotStateSample::plan_clock_ns, which runs at the
  /// loop's pace while it tracks), from the planned time the loop last published.
  template <class RefFn>
  void publishPlanAlongPath(RefFn&& ref) {
    const RobotStateSample& state = link->states.readFromReader();
    if (state.t_ns == 0) return publishPlan(ref);  // before the first cycle planned time is now
    publishPlanFrom(ref, state.plan_clock_ns, static_cast<double>(state.plan_clock_ns) * 1e-9);
  }

  /// A plan starting at `t_start_ns` from `ref(ref_t0_s)`, following `ref`'s acceleration from
  /// there (sampled at stage midpoints) for `stages` stages of `dt_s`.
  template <class RefFn>
  void publishPlanFrom(RefFn&& ref, std::int64_t t_start_ns, double ref_t0_s, int stages = 50, double dt_s = 0.02) {
    PlannerCommand& c = link->commands.writerSlot();
    c.kind = PlannerCommand::Kind::kFollow;
    control::Plan& p = c.plan;
    const double t0 = ref_t0_s;
    p.sequence = ++sequence;
    p.t_start_ns = t_start_ns;
    p.dt_s = dt_s;
    p.dof = 7;
    p.stages = stages;
    ref(t0, scratch);
    for (int j = 0; j < 7; ++j) {
      p.q0_rad[j] = scratch.q[j];
      p.v0_rad_s[j] = scratch.v[j];
    }
    for (int i = 0; i < stages; ++i) {
      ref(t0 + (i + 0.5) * dt_s, scratch);
      for (int j = 0; j < 7; ++j) p.a_rad_s2[static_cast<std::size_t>(i)][j] = scratch.a[j];
    }
    link->commands.publishFromWriter();
  }

  /// `cycles` cycles under a planner that replans `ref` every 20 ms: a heartbeat and a plan of
  /// 50 x 20 ms from the current time every 20 cycles.
  template <class RefFn>
  void replan(const RefFn& ref, int cycles) {
    for (int k = 0; k < cycles; ++k) {
      if (k % 20 == 0) {
        beat();
        publishPlan(ref);
      }
      cycle();
    }
  }

  void publishRaw(const control::Plan& plan) { link->commands.writeFromWriter({PlannerCommand::Kind::kFollow, plan}); }

  /// The planner's stop: no plan numbered up to this one is followed any more.
  void publishStop() {
    PlannerCommand& c = link->commands.writerSlot();
    c.kind = PlannerCommand::Kind::kStop;
    c.plan.sequence = ++sequence;
    link->commands.publishFromWriter();
  }

  model::RobotDescription desc;
  sim::MujocoArm arm;
  sim::SimArmIo io;
  std::unique_ptr<PlannerLink> link;
  std::unique_ptr<rt::TripleBuffer<HumanFrame>> humans;  ///< the torque loop's; nobody unless a test publishes
  std::unique_ptr<TelemetryRing> telemetry;
  TorqueLoop loop;
  TelemetrySample last{};
  std::int64_t t_ns = 1'000'000'000;  // the clock starts at 1 s
  std::int64_t period_ns = 1'000'000;
  std::uint64_t sequence = 0;
  RefState scratch{Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(7)};
};

/// Smooth back-and-forth move of every joint by `amplitude_rad` around `q_start`: 2 s cosine out,
/// 0.5 s rest, 2 s cosine back, 0.5 s rest, repeating (period 5 s). Peak velocity
/// amplitude * pi / 4 [rad/s], peak acceleration amplitude * pi^2 / 8 [rad/s^2].
struct CosineShuttle {
  Eigen::VectorXd q_start;
  double amplitude_rad = 0.3;
  double t0_s = 1.0;
  static constexpr double kMove_s = 2.0;
  static constexpr double kPeriod_s = 5.0;

  void operator()(double t_s, RefState& out) const {
    const double tau = std::fmod(std::max(0.0, t_s - t0_s), kPeriod_s);
    double s = 0, ds = 0, dds = 0;
    const double w = M_PI / kMove_s;
    if (tau < kMove_s) {
      s = 0.5 * (1 - std::cos(w * tau));
      ds = 0.5 * w * std::sin(w * tau);
      dds = 0.5 * w * w * std::cos(w * tau);
    } else if (tau < 2.5) {
      s = 1;
    } else if (tau < 2.5 + kMove_s) {
      const double u = tau - 2.5;
      s = 0.5 * (1 + std::cos(w * u));
      ds = -0.5 * w * std::sin(w * u);
      dds = -0.5 * w * w * std::cos(w * u);
    }
    for (int j = 0; j < 7; ++j) {
      out.q[j] = q_start[j] + amplitude_rad * s;
      out.v[j] = amplitude_rad * ds;
      out.a[j] = amplitude_rad * dds;
    }
  }
};

}  // namespace cosmik::daemon::testing
