#pragma once
// One closed-loop episode of cosmikd's own control path in simulated time: the daemon's
// TorqueLoop at 1 kHz on the MuJoCo plant (an in-process simulated arm, drivers/sim/sim_arm_io.hpp)
// and its PlannerLoop every planning period, configured by a daemon config. The scenario reaches
// the planner through the inputs the LCM thread fills: the static obstacles as a scene, the
// moving ones as an estimator's frames (estimator_feed.hpp), the goals one after the other. Each
// planner iteration's output reaches the torque loop only after the iteration's measured compute
// time (or a fixed latency), so planner latency acts on the plant as it would on hardware.
#include <optional>
#include <string>
#include <vector>

#include "daemon/config/daemon_config.hpp"
#include "drivers/sim/mujoco_arm.hpp"
#include "planner/gbmpc/gbmpc_options.hpp"
#include "tools/bench/estimator_feed.hpp"
#include "tools/bench/gbmpc_joint_planner.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct EpisodeOptions {
  /// What cosmikd would run (its robot, torque loop, gains, planner, human and goal policies),
  /// with the trial's planner settings already applied.
  daemon::DaemonConfig daemon;
  sim::PlantConfig plant;
  /// When set, every planner iteration's output reaches the torque loop this long after the
  /// iteration began instead of after its measured compute time, and the rollouts per step stay
  /// at planner.mppi.samples (the sample budget would follow the measured time): the episode is
  /// then reproducible, on a loaded machine and at any thread count. [s]
  std::optional<double> fixed_latency_s;
  EstimatorModel estimator;
  /// When set, the planner loop plans with GB-MPC (Ipopt, these options) instead of MPPI; the
  /// problem's costs, limits and horizon are still daemon.planner's.
  std::optional<gbmpc::GbmpcOptions> gbmpc;
  /// Where to write the plant-rate CSV (empty: none).
  std::string trajectory_csv;
};

struct EpisodeResult {
  bool success = false;             ///< every goal reached (as the daemon judges it) and within tolerance at the end, no collision, no fault
  bool collided = false;            ///< robot-obstacle clearance < 0 at some plant step
  bool self_collided = false;       ///< self-pair clearance < 0 at some plant step
  std::string fault;                ///< the torque loop's latched fault ("" when none)
  int goals_reached = 0;
  int goals_total = 0;
  double dist_to_target_cm = 0.0;   ///< final TCP position error to the current goal. [cm]
  double orientation_error_rad = 0.0;  ///< final TCP orientation error. [rad]
  double min_dist_cm = 0.0;         ///< smallest robot-obstacle clearance over the episode. [cm]
  double min_self_dist_cm = 0.0;    ///< smallest self-pair clearance. [cm]
  /// sum_k |tau_{k+1} - tau_k|^2 of the joint torque applied at 1 kHz, from the first commanded one. [N^2 m^2]
  double smoothness = 0.0;
  double episode_s = 0.0;           ///< simulated time until the last goal was reached, or the timeout. [s]
  double wall_s = 0.0;              ///< wall time of the whole episode. [s]
  int torque_clamps = 0;            ///< joint torques the plant clamped to the effort limit (count)
  std::uint64_t contact_brakes = 0; ///< plans the contact guard replaced by the fastest stop
  std::uint64_t speed_scaled_cycles = 0;  ///< torque-loop cycles slowed by speed and separation monitoring
  std::uint64_t loop_stops = 0;     ///< torque loop stops on stale plans or a lost planner heartbeat
  std::vector<double> plan_ms;      ///< wall time of every planning iteration that planned. [ms]
  GbmpcTally gbmpc;                 ///< how GB-MPC's solves ended (EpisodeOptions::gbmpc only)
};

/// Runs `scenario` once. The plant loads the daemon's robot URDF.
EpisodeResult runEpisode(const Scenario& scenario, const EpisodeOptions& options);

}  // namespace cosmik::bench
