#pragma once
// One closed-loop episode: the MuJoCo plant at 1 kHz driven by the plan follower, the MPPI
// planner every plan period from the measured state, each new plan applied only after its
// measured compute time (so planner latency acts on the plant as it would on hardware).
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "drivers/sim/mujoco_arm.hpp"
#include "planner/control/plan_follower.hpp"
#include "planner/control/replan_start.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "tools/bench/estimator_view.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct EpisodeOptions {
  mppi::MppiConfig planner;
  sim::PlantConfig plant;
  control::FollowerGains gains = control::defaultPandaGains();
  control::ReplanPolicy replan;
  /// Ends the episode once the arm has rested at the last goal within tolerance this long. [s]
  double settle_s = 0.5;
  /// ... and with a joint speed (norm) below this, so the final error is the resting one. [rad/s]
  double settle_speed_rad_s = 0.02;
  /// When set, every plan reaches the plant this long after its start instead of after its
  /// measured compute time: makes an episode reproducible on a loaded machine. [s]
  std::optional<double> fixed_latency_s;
  /// How the planner sees the scenario's moving capsules (its static ones it sees exactly).
  EstimatorModel estimator;
  /// Where to write the plant-rate CSV (empty: none).
  std::string trajectory_csv;
};

struct EpisodeResult {
  bool success = false;             ///< every goal reached, last one held at the end, no collision
  bool collided = false;            ///< robot-obstacle clearance < 0 at some plant step
  bool self_collided = false;       ///< self-pair clearance < 0 at some plant step
  int goals_reached = 0;
  int goals_total = 0;
  double dist_to_target_cm = 0.0;   ///< final TCP position error to the current goal. [cm]
  double orientation_error_rad = 0.0;  ///< final TCP orientation error (0 without one). [rad]
  double min_dist_cm = 0.0;         ///< smallest robot-obstacle clearance over the episode. [cm]
  double min_self_dist_cm = 0.0;    ///< smallest self-pair clearance. [cm]
  double smoothness = 0.0;          ///< sum_k |tau_{k+1} - tau_k|^2 over 1 kHz commands. [N^2 m^2]
  double episode_s = 0.0;           ///< simulated time until success or timeout. [s]
  double wall_s = 0.0;              ///< wall time of the whole episode. [s]
  int torque_clamps = 0;            ///< joint torques clamped to the effort limit (count)
  int replans_from_measured = 0;    ///< planning steps that started from the measured state
  std::vector<double> plan_ms;      ///< wall time of every planning step. [ms]
};

/// Runs `scenario` once. The plant loads the same URDF as the planner (robot.urdf_path).
EpisodeResult runEpisode(const Scenario& scenario, const model::RobotDescription& robot,
                         const EpisodeOptions& options);

}  // namespace cosmik::bench
