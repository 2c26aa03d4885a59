#pragma once
// Everything cosmikd reads from its YAML file (format: systemd/cosmikd.yaml, which documents
// every key). Loaded and checked completely before anything starts: a bad file is one error
// naming the key and the reason.
#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "daemon/config/fault_injection.hpp"
#include "daemon/human_input/body_model.hpp"
#include "daemon/lcm_io/black_box.hpp"
#include "daemon/planner_loop/human_prediction.hpp"
#include "daemon/planner_loop/sample_budget.hpp"
#include "daemon/torque_loop/torque_loop_config.hpp"
#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/sim/mujoco_arm.hpp"
#include "planner/control/plan_follower.hpp"
#include "planner/control/replan_start.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/contact_guard.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::daemon {

/// Axis-aligned box in the world (robot base) frame.
struct WorldBox {
  Eigen::Vector3d min_m = Eigen::Vector3d::Constant(-1.0);  ///< [m]
  Eigen::Vector3d max_m = Eigen::Vector3d::Constant(1.0);   ///< [m]
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const {
    return (p.array() >= min_m.array()).all() && (p.array() <= max_m.array()).all();
  }
};

/// Scheduling of one thread (rt::ThreadConfig without the name).
struct ThreadPlacement {
  int fifo_priority = 0;       ///< 1..99 SCHED_FIFO, 0 SCHED_OTHER
  std::vector<int> cpus;       ///< empty: any CPU
};

/// What the planner does when the estimator has been silent longer than max_age.
enum class StaleHumanPolicy : std::uint8_t {
  kStop,     ///< bring the arm to rest and hold until fresh data arrives
  kInflate,  ///< keep planning against the last capsules grown by age x speed bound
};

/// An estimator whose frames are accepted (human_*_t.source).
struct HumanSource {
  std::string name;
  /// Its clock minus this host's, as measured (chronyc tracking, ptp4l) for an estimator on
  /// another machine: its capture times are moved onto this host's clock by it. [us]
  std::chrono::microseconds clock_offset{0};
};

/// How the planner takes the position uncertainty an estimator reports with its capsules
/// (human_capsules_t.position_std_m, 1 sigma per axis of both endpoints).
enum class HumanUncertaintyMode : std::uint8_t {
  kInflate,  ///< the capsules grown by sigmas std-devs
  kSample,   ///< rollout blocks see the person drawn from the uncertainty (mppi::PersonDraws)
};

struct HumanUncertaintyConfig {
  HumanUncertaintyMode mode = HumanUncertaintyMode::kInflate;
  /// Radii grow by this many std-devs: always for the torque loop's safety layer (and the
  /// viewer), for the planner under kInflate. [-]
  double sigmas = 3.0;
  /// kSample: copies of the scene, block b of the rollouts sees draw b mod draws. Odd, so that
  /// every draw meets narrow and wide blocks alike (every 4th block samples wide).
  int draws = 7;
  double clip_sigmas = 2.0;      ///< kSample: a drawn endpoint lies at most this many std-devs from the reported one. [-]
  /// kSample: the planner's capsules still grow by this many std-devs. With clip_sigmas +
  /// residual_sigmas <= sigmas every draw lies inside the inflated capsule. [-]
  double residual_sigmas = 1.0;
};

struct HumanInputConfig {
  /// The estimators whose frames are accepted, in order of preference: the planner follows the
  /// first one whose data is fresh. Ordering, staleness and sequence gaps are kept per source.
  std::vector<HumanSource> sources{{"cosmik-human", {}}};
  std::chrono::milliseconds max_age{250};  ///< older data is stale (capture to now)
  StaleHumanPolicy stale_policy = StaleHumanPolicy::kStop;
  double speed_bound_m_s = 2.0;       ///< human approach speed for inflation (ISO 13855 uses 2 m/s for hands). [m/s]
  /// Grow every capsule by its age x speed_bound_m_s also while fresh: the person has moved
  /// since the capture (transport latency plus the planner's own step).
  bool inflate_by_age = true;
  double max_inflation_m = 0.3;       ///< beyond this the inflate policy stops too. [m]
  bool required = true;               ///< before the first message the human counts as stale
  std::chrono::milliseconds max_future{5};  ///< capture times further ahead of our clock (after the source's offset) are rejected
  double max_radius_m = 0.5;          ///< larger capsule radii are rejected as absurd. [m]
  WorldBox box{Eigen::Vector3d(-2.5, -2.5, -1.5), Eigen::Vector3d(2.5, 2.5, 2.5)};  ///< every endpoint inside (feet stand below the table top)
  human_input::BodyModel body_model = human_input::defaultBodyModel();  ///< for human_keypoints_t
  HumanPredictionConfig prediction;   ///< moving capsules planned where they will be
  HumanUncertaintyConfig uncertainty; ///< the estimator's reported position std-dev
};

struct GoalPolicy {
  WorldBox box{Eigen::Vector3d(-0.9, -0.9, 0.0), Eigen::Vector3d(0.9, 0.9, 1.2)};  ///< TCP targets inside
  double settle_speed_rad_s = 0.05;   ///< joint speed (norm) below which a goal within tolerance counts as reached
  std::chrono::milliseconds settle_time{200};
  double max_position_tolerance_m = 0.1;   ///< goals asking for looser tolerances are rejected
};

struct LcmChannels {
  std::string human_capsules = "COSMIK_HUMAN_CAPSULES";
  std::string human_keypoints = "COSMIK_HUMAN_KEYPOINTS";
  std::string scene = "COSMIK_SCENE";
  std::string goal = "COSMIK_GOAL";
  std::string command = "COSMIK_COMMAND";
  std::string robot_state = "COSMIK_ROBOT_STATE";
  std::string plan = "COSMIK_PLAN";
  std::string status = "COSMIK_STATUS";
  std::string rollouts = "COSMIK_ROLLOUTS";
};

/// An IPv4 address or network.
struct Ipv4Network {
  std::uint32_t address = 0;  ///< host byte order, the bits outside the mask zero
  std::uint32_t mask = 0;     ///< host byte order
  std::string text;           ///< as configured, for messages
};

struct LcmConfig {
  std::string url = "udpm://239.255.76.67:7667?ttl=0";
  LcmChannels channels;
  double robot_state_rate_hz = 200.0;  ///< robot_state_t publication rate (>= 100). [Hz]
  double rollouts_rate_hz = 0.0;       ///< rollouts_t publication rate for viewers (0: off, <= 10). [Hz]
  /// Besides processes on this host, who may send to cosmikd (daemon/lcm_io/lcm_input_filter.hpp).
  std::vector<std::string> accept_interfaces;  ///< every datagram that arrives on these interfaces
  std::vector<Ipv4Network> accept_peers;       ///< datagrams from these addresses or networks
};

/// The signed channel of goals, scenes and commands (lcmtypes/operator_mac.hpp).
struct OperatorConfig {
  std::string key_file = "/etc/cosmik/operator.key";  ///< resolved against the config file's directory
  std::chrono::milliseconds max_age{1000};    ///< older publication times (utime) are refused
  std::chrono::milliseconds max_future{100};  ///< publication times further ahead are refused
  bool accept_enable_resume = false;          ///< ENABLE and RESUME (they make the arm move); STOP, HOLD, DISABLE always
};

struct DaemonConfig {
  std::string source_path;             ///< the file this was read from
  std::string robot_yaml;              ///< resolved robot description (planner/robots/...)
  model::RobotDescription robot;       ///< loaded from robot_yaml
  arm::ArmDriverConfig arm;
  TorqueLoopConfig torque_loop;
  control::FollowerGains gains;
  ThreadPlacement torque_thread{80, {}};
  ThreadPlacement planner_thread{0, {}};
  mppi::MppiConfig planner;
  SampleBudgetConfig sample_budget;  ///< rollouts per step adapt to the planning period
  control::ReplanPolicy replan;
  mppi::ContactGuardConfig contact_guard;  ///< planner.contact_guard
  LcmConfig lcm;
  HumanInputConfig human;
  GoalPolicy goals;
  mppi::Scene static_scene;            ///< obstacles known at start (a scene_t replaces them)
  OperatorConfig operator_channel;     ///< `operator:`
  bool require_rt = false;             ///< missing real-time permission is fatal
  bool enable_on_start = true;         ///< enable the motors at start (else wait for ENABLE)
  std::chrono::milliseconds enable_timeout{1000};
  std::chrono::milliseconds status_period{20};  ///< status_t publication period (the planner's)
  BlackBoxConfig black_box;            ///< safety.black_box
  FaultInjection fault_injection;      ///< tests against the simulated arm only (fault_injection.hpp)
  /// `plant:`, the simulated arm's plant beyond the URDF (drivers/sim/plant_yaml.hpp), read by
  /// cosmik-simarm and cosmik-bench from the same file; PlantConfig's defaults when absent.
  /// The daemon itself does not use it.
  sim::PlantConfig plant;
};

/// Reads and checks `path`. Throws std::invalid_argument("<path>: <key>: <reason>"); unknown
/// keys are errors (a typo must not silently leave a safety setting at its default).
[[nodiscard]] DaemonConfig loadDaemonConfig(const std::string& path);

}  // namespace cosmik::daemon
