#pragma once
// Speed and separation monitoring (ISO/TS 15066 §5.5.4, now ISO 10218-2:2025) in the torque
// loop: every cycle, the robot's capsules at the measured pose against the newest human capsules.
// It measures the separation and the speed at which the closest robot points approach the person,
// and gives the largest time scaling of the followed plan (1: as planned, 0: a category-2 stop)
// under which
//   - the separation (the smallest robot-human distance) stays above the protective separation distance
//       S_p = v_h (T_r + T_s) + v_r T_r + B + C + Z,
//     with v_r the robot's approach speed, T_s and B its stopping time and distance at the speed
//     it would then have, and a slow-down band in front of S_p, so the arm decelerates smoothly;
//     a robot point moving away from the person is not slowed by this (it only gains separation,
//     and yielding to someone who comes at the arm needs that motion);
//   - every robot point within collaborative_distance_m of a person moves at most
//     collaborative_speed_m_s towards or along them (cap_retreat: in any direction), and points
//     heading there slow down along a braking curve.
// The plan's path is kept; only its timing changes (TorqueLoop follows the plan on a clock that
// runs at the scale). The planner is not trusted: nothing here depends on what it saw.
//
// Bounded time: R robot capsules (11 on the Panda) x N human capsules (at most kMaxHumanCapsules
// = 64) segment-segment distances, plus three forward kinematics: at most 704 closed-form
// distances, tens of microseconds, well inside the 1 ms cycle (bench: speed_separation_benchmark).
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "daemon/inputs/input_frames.hpp"
#include "planner/geometry/primitives.hpp"
#include "planner/model/robot_description.hpp"

namespace cosmik::daemon {

/// The terms of S_p and the collaborative limits. Defaults are for a person whose pose comes from
/// a markerless estimator and a Panda stopping at the torque loop's stop_accel_fraction.
struct SpeedSeparationConfig {
  bool enabled = true;
  /// v_h: how fast a person approaches. ISO 13855: 2.0 m/s for a hand or arm within 0.5 m
  /// (1.6 m/s walking). Also applied to the capsules' age (capture to now): the person has
  /// moved by up to v_h x age since they were seen. [m/s]
  double human_speed_m_s = 2.0;
  /// T_r: from a cycle's feedback to the torque that reacts to it: the cycle computes the
  /// command the next exchange sends, 2 cycles at 1 kHz. The estimator's latency is not here:
  /// it is in the capsules' age. [s]
  double reaction_time_s = 0.002;
  /// T_s and B: the stopping time and distance at collaborative_speed_m_s, a robot point's speed
  /// at the collaborative limit. At another speed v the monitor takes T_s v / v_c and B (v / v_c)^2
  /// (constant deceleration). Source: the torque loop's time-scaled stop at stop_accel_fraction
  /// of each joint's a_max; tests/daemon/torque_loop/speed_separation_test measures it on the
  /// simulated Panda and checks these bound it. [s], [m]
  double stopping_time_s = 0.1;
  double stopping_distance_m = 0.0125;
  /// C: intrusion distance. 0: the capsules enclose the whole limb (the estimator sees it, not
  /// a light curtain that notices a hand only once it is in). [m]
  double intrusion_distance_m = 0.0;
  /// Z = Z_d + Z_r: the estimator's error beyond the capsule radii it states, plus the robot's
  /// position uncertainty (encoders and the capsule model, about 1 mm). [m]
  double position_uncertainty_m = 0.02;
  /// In front of S_p the arm's approach is slowed over the distance it would cover in this time:
  /// a smooth slow-down rather than a stop at the line. [s]
  double slowdown_time_s = 0.2;
  /// Robot points this close to a person move at most collaborative_speed_m_s (ISO 10218-1
  /// reduced speed: 0.25 m/s). [m], [m/s]
  double collaborative_distance_m = 0.2;
  double collaborative_speed_m_s = 0.25;
  /// Whether the collaborative limit also counts motion straight away from the person. false: it
  /// counts the speed towards and along them only. The reduced speed bounds what an impact on
  /// the person can carry; a point moving away from them brings no impact, and capping it would
  /// hold the arm in the way of someone who comes at it (the planner moves it aside). true: every
  /// direction, as ISO 10218-1's reduced speed reads for the TCP.
  bool cap_retreat = false;
  /// Points outside the collaborative zone may approach it at most at the speed from which this
  /// deceleration brings them to collaborative_speed_m_s at its edge. Half of what the stop achieves
  /// (collaborative_speed_m_s / stopping_time_s), leaving room for the tracking lag. [m/s^2]
  double zone_deceleration_m_s2 = 1.25;
  /// After a slow-down the scale returns to 1 no faster than over this time. [s]
  double resume_time_s = 0.5;
};

/// The monitor's reading in one cycle.
struct SeparationReading {
  /// Smallest robot-human surface distance less v_h x age; +inf when nobody is seen. [m]
  double separation_m = std::numeric_limits<double>::infinity();
  /// S_p at the closest pair's measured speeds. [m]
  double protective_separation_m = 0.0;
  /// Measured speed of the closest robot point towards the person (negative: away). [m/s]
  double approach_speed_m_s = 0.0;
  /// Largest measured speed of a robot point within collaborative_distance_m of a person. [m/s]
  double near_person_speed_m_s = 0.0;
  /// Largest time scaling of the path velocity the limits allow, in [0, 1].
  double allowed_scale = 1.0;
};

class SpeedSeparationMonitor {
 public:
  /// Sizes everything once. Throws std::invalid_argument for an inconsistent config (a term < 0,
  /// collaborative speed, stopping time, deceleration or resume time not > 0).
  SpeedSeparationMonitor(const model::RobotDescription& robot, const SpeedSeparationConfig& config);

  /// Takes a new frame of human capsules (torque thread). An empty frame: nobody is seen.
  void setHumans(const HumanFrame& frame) noexcept;

  /// One cycle at `t_ns` (CLOCK_MONOTONIC, the capsules' time base): the robot at the measured
  /// `q_rad` moving at the measured `v_rad_s`, and `v_path_rad_s`, the followed plan's velocity
  /// at scale 1 (zero when not following a plan). No allocation, locks or exceptions.
  const SeparationReading& evaluate(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& v_rad_s,
                                    const Eigen::VectorXd& v_path_rad_s, std::int64_t t_ns) noexcept;

  [[nodiscard]] const SeparationReading& reading() const noexcept { return reading_; }
  [[nodiscard]] const SpeedSeparationConfig& config() const noexcept { return config_; }

  /// S_p for a robot point moving at `speed_m_s`, `approach_m_s` of it towards the person. [m]
  [[nodiscard]] double protectiveSeparation(double speed_m_s, double approach_m_s) const noexcept;

 private:
  /// World capsules and their motion at one joint velocity: endpoint velocities and the link's
  /// angular speed, by forward kinematics at q and q + h v.
  struct RobotMotion {
    std::vector<Eigen::Vector3d> v_p0, v_p1;  ///< endpoint velocities. [m/s]
    std::vector<double> omega;                ///< link angular speed. [rad/s]
    Eigen::Vector3d v_tcp = Eigen::Vector3d::Zero();  ///< [m/s]
  };
  void placeRobot(const Eigen::VectorXd& q_rad) noexcept;
  void robotMotion(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& v_rad_s, RobotMotion& out) noexcept;
  /// Largest scale of a point whose path speed is `speed_m_s` (of which `approach_m_s` towards
  /// the person) at separation `separation_m` that keeps S_p and the slow-down band.
  [[nodiscard]] double separationScale(double separation_m, double speed_m_s, double approach_m_s) const noexcept;
  /// Largest scale of a point at `separation_m` with path speed `speed_m_s` under the
  /// collaborative limit and the braking curve towards it.
  [[nodiscard]] double zoneScale(double separation_m, double speed_m_s) const noexcept;

  const model::RobotDescription& robot_;
  SpeedSeparationConfig config_;
  int n_humans_ = 0;
  std::array<geometry::Capsule, kMaxHumanCapsules> humans_{};
  std::int64_t capture_ns_ = 0;

  // Scratch, sized once.
  std::vector<Eigen::Isometry3d> X_world_body_, X_moved_;
  std::vector<geometry::Capsule> capsules_world_, capsules_moved_;  ///< at q and at q + h v
  Eigen::Vector3d p_tcp_ = Eigen::Vector3d::Zero();
  Eigen::VectorXd q_moved_;
  RobotMotion measured_, path_;
  SeparationReading reading_{};
};

}  // namespace cosmik::daemon
