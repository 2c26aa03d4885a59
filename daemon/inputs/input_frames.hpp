#pragma once
// Validated inputs as they travel from the LCM thread to the planner thread through triple
// buffers: fixed-size and trivially copyable, in the world (robot base) frame, with the times
// the daemon needs to judge their age on its own clock.
#include <array>
#include <cstdint>
#include <type_traits>

namespace cosmik::daemon {

/// Capacity of one human frame: the human_capsules_t wire maximum, also for capsules built from
/// keypoints.
inline constexpr int kMaxHumanCapsules = 64;
inline constexpr int kMaxSceneCapsules = 64;
inline constexpr int kMaxSceneSpheres = 64;
inline constexpr int kMaxSceneBoxes = 32;

struct WorldCapsule {
  std::array<double, 3> p_a_m{};  ///< [m]
  std::array<double, 3> p_b_m{};  ///< [m]
  /// Including the uncertainty inflation, human.uncertainty.sigmas x position_std_m: the
  /// conservative person the torque loop guards. [m]
  double radius_m = 0.0;
  std::int8_t body_part = 0;      ///< human_capsules_t PART_*
  double position_std_m = 0.0;    ///< the estimator's 1-sigma endpoint uncertainty per axis (0: none reported). [m]
};

struct HumanFrame {
  std::uint64_t sequence = 0;        ///< estimator's frame number
  std::int64_t receive_ns = 0;       ///< arrival, CLOCK_MONOTONIC. [ns]
  /// Capture instant on CLOCK_MONOTONIC: arrival minus the transport latency the estimator's
  /// wall-clock timestamp implies (never after arrival). Ages are measured from here. [ns]
  std::int64_t capture_ns = 0;
  int n = 0;
  std::array<WorldCapsule, kMaxHumanCapsules> capsules{};
};

struct WorldSphere {
  std::array<double, 3> center_m{};
  double radius_m = 0.0;
};

struct WorldBoxObstacle {
  std::array<double, 3> center_m{};
  std::array<double, 4> quat_wxyz{1.0, 0.0, 0.0, 0.0};  ///< unit
  std::array<double, 3> half_extents_m{};
};

struct SceneFrame {
  std::uint64_t sequence = 0;
  std::int64_t receive_ns = 0;   ///< CLOCK_MONOTONIC. [ns]
  int n_capsules = 0, n_spheres = 0, n_boxes = 0;
  std::array<WorldCapsule, kMaxSceneCapsules> capsules{};
  std::array<WorldSphere, kMaxSceneSpheres> spheres{};
  std::array<WorldBoxObstacle, kMaxSceneBoxes> boxes{};
};

struct GoalFrame {
  std::int64_t goal_id = -1;
  std::int64_t receive_ns = 0;    ///< CLOCK_MONOTONIC. [ns]
  bool joint_goal = false;
  std::array<double, 3> p_world_tcp_m{};
  std::array<double, 4> quat_world_tcp_wxyz{1.0, 0.0, 0.0, 0.0};  ///< unit
  double position_tolerance_m = 0.0;
  double orientation_tolerance_rad = 0.0;
  int dof = 0;
  std::array<double, 16> q_rad{};  ///< joint goal. [rad]
  double joint_tolerance_rad = 0.0;
};

static_assert(std::is_trivially_copyable_v<HumanFrame> && std::is_trivially_copyable_v<SceneFrame> &&
              std::is_trivially_copyable_v<GoalFrame>, "input frames cross threads through wait-free copies");

}  // namespace cosmik::daemon
