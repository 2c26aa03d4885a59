#include "daemon/inputs/input_validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cosmik::daemon {
namespace {

// LCM gives fixed-size fields as C arrays and rows of variable-length arrays as std::vector:
// the helpers take either.
template <class V3>
bool finite3(const V3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

template <class V3>
bool inside(const WorldBox& box, const V3& p) { return box.contains(Eigen::Vector3d(p[0], p[1], p[2])); }

std::string indexed(const char* field, int i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

template <class V3>
std::array<double, 3> copy3(const V3& p) { return {p[0], p[1], p[2]}; }

template <class V4>
std::array<double, 4> normalized4(const V4& q) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return {q[0] / norm, q[1] / norm, q[2] / norm, q[3] / norm};
}

/// "" or why a (w, x, y, z) quaternion is not a rotation.
template <class V4>
std::string checkQuaternion(const V4& q, const std::string& field) {
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(q[i])) return field + ": not finite";
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > 1e-3) return field + ": not a unit quaternion (norm " + std::to_string(norm) + ")";
  return "";
}

template <class V3>
std::string checkCapsule(const V3& a, const V3& b, double radius, const HumanInputConfig& config,
                         const std::string& field) {
  if (!finite3(a) || !finite3(b)) return field + ": endpoint not finite";
  if (!std::isfinite(radius) || !(radius > 0.0)) return field + ": radius must be > 0";
  if (radius > config.max_radius_m) return field + ": radius above " + std::to_string(config.max_radius_m) + " m";
  if (!inside(config.box, a) || !inside(config.box, b)) return field + ": endpoint outside the human box";
  return "";
}

}  // namespace

std::int64_t saturatingSub(std::int64_t a, std::int64_t b) {
  std::int64_t d = 0;
  if (!__builtin_sub_overflow(a, b, &d)) return d;
  return b < 0 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int64_t>::min();
}

std::int64_t captureMonotonicNs(std::int64_t utime_us, ReceiveTime now) {
  // Clamped before scaling to ns (utime is any int64 on the wire): from arrival back to boot at most.
  const std::int64_t latency_us =
      std::clamp<std::int64_t>(saturatingSub(now.wall_us, utime_us), 0, now.monotonic_ns / 1000);
  return now.monotonic_ns - latency_us * 1000;
}

std::string checkHumanCapsules(const human_capsules_t& msg, const HumanInputConfig& config, ReceiveTime now,
                               HumanFrame& out) {
  if (msg.frame_id != kWorldFrame) return "frame_id: '" + msg.frame_id + "', only 'world' is accepted";
  if (msg.n_capsules < 0 || msg.n_capsules > kMaxHumanCapsules) return "n_capsules: outside 0..64";
  if (msg.n_position_std != 0 && msg.n_position_std != msg.n_capsules) return "n_position_std: must be 0 or n_capsules";
  const std::int64_t ahead_us = saturatingSub(msg.utime, now.wall_us);
  if (ahead_us > std::chrono::duration_cast<std::chrono::microseconds>(config.max_future).count())
    return "utime: " + std::to_string(ahead_us / 1000) + " ms in the future";
  const std::int64_t age_us = saturatingSub(now.wall_us, msg.utime);
  if (age_us > std::chrono::duration_cast<std::chrono::microseconds>(config.max_age).count())
    return "utime: " + std::to_string(age_us / 1000) + " ms old, stale on arrival";
  for (int i = 0; i < msg.n_capsules; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (std::string e = checkCapsule(msg.p_a_m[si], msg.p_b_m[si], msg.radius_m[si], config, indexed("capsules", i)); !e.empty())
      return e;
    if (msg.n_position_std > 0 && (!std::isfinite(msg.position_std_m[si]) || msg.position_std_m[si] < 0.0 ||
                                   msg.position_std_m[si] > config.max_radius_m))
      return indexed("position_std_m", i) + ": must be finite and in [0, max_radius_m]";
  }
  out.sequence = static_cast<std::uint64_t>(msg.sequence);
  out.receive_ns = now.monotonic_ns;
  out.capture_ns = captureMonotonicNs(msg.utime, now);
  out.n = msg.n_capsules;
  for (int i = 0; i < msg.n_capsules; ++i) {
    const auto si = static_cast<std::size_t>(i);
    WorldCapsule& c = out.capsules[si];
    c.p_a_m = copy3(msg.p_a_m[si]);
    c.p_b_m = copy3(msg.p_b_m[si]);
    c.position_std_m = msg.n_position_std > 0 ? msg.position_std_m[si] : 0.0;
    c.radius_m = msg.radius_m[si] + config.uncertainty.sigmas * c.position_std_m;
    c.body_part = msg.body_part[si];
  }
  return "";
}

std::string checkScene(const scene_t& msg, const HumanInputConfig& config, ReceiveTime now, SceneFrame& out) {
  if (msg.frame_id != kWorldFrame) return "frame_id: '" + msg.frame_id + "', only 'world' is accepted";
  if (msg.n_capsules < 0 || msg.n_capsules > kMaxSceneCapsules) return "n_capsules: outside 0..64";
  if (msg.n_spheres < 0 || msg.n_spheres > kMaxSceneSpheres) return "n_spheres: outside 0..64";
  if (msg.n_boxes < 0 || msg.n_boxes > kMaxSceneBoxes) return "n_boxes: outside 0..32";
  // Scene objects may be large (a table): only human-sized radii are bounded by max_radius_m.
  HumanInputConfig scene_limits = config;
  scene_limits.max_radius_m = 10.0;
  for (int i = 0; i < msg.n_capsules; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (std::string e = checkCapsule(msg.capsule_p_a_m[si], msg.capsule_p_b_m[si], msg.capsule_radius_m[si],
                                     scene_limits, indexed("capsules", i));
        !e.empty())
      return e;
  }
  for (int i = 0; i < msg.n_spheres; ++i) {
    const auto si = static_cast<std::size_t>(i);
    if (std::string e = checkCapsule(msg.sphere_center_m[si], msg.sphere_center_m[si], msg.sphere_radius_m[si],
                                     scene_limits, indexed("spheres", i));
        !e.empty())
      return e;
  }
  for (int i = 0; i < msg.n_boxes; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const std::string field = indexed("boxes", i);
    if (!finite3(msg.box_center_m[si]) || !inside(config.box, msg.box_center_m[si]))
      return field + ": centre not finite or outside the human box";
    if (std::string e = checkQuaternion(msg.box_quat_wxyz[si], field + ".quat_wxyz"); !e.empty()) return e;
    const std::vector<double>& h = msg.box_half_extents_m[si];
    if (!finite3(h) || !(h[0] > 0 && h[1] > 0 && h[2] > 0) || std::max({h[0], h[1], h[2]}) > 10.0)
      return field + ": half extents must be in (0, 10] m";
  }
  out.sequence = static_cast<std::uint64_t>(msg.sequence);
  out.receive_ns = now.monotonic_ns;
  out.n_capsules = msg.n_capsules;
  out.n_spheres = msg.n_spheres;
  out.n_boxes = msg.n_boxes;
  for (int i = 0; i < msg.n_capsules; ++i) {
    const auto si = static_cast<std::size_t>(i);
    out.capsules[si] = WorldCapsule{copy3(msg.capsule_p_a_m[si]), copy3(msg.capsule_p_b_m[si]), msg.capsule_radius_m[si], 0};
  }
  for (int i = 0; i < msg.n_spheres; ++i) {
    const auto si = static_cast<std::size_t>(i);
    out.spheres[si] = WorldSphere{copy3(msg.sphere_center_m[si]), msg.sphere_radius_m[si]};
  }
  for (int i = 0; i < msg.n_boxes; ++i) {
    const auto si = static_cast<std::size_t>(i);
    out.boxes[si] = WorldBoxObstacle{copy3(msg.box_center_m[si]), normalized4(msg.box_quat_wxyz[si]),
                                     copy3(msg.box_half_extents_m[si])};
  }
  return "";
}

std::string checkGoal(const goal_t& msg, const model::RobotDescription& robot, const GoalPolicy& policy,
                      ReceiveTime now, GoalFrame& out) {
  GoalFrame g;
  g.goal_id = msg.goal_id;
  g.receive_ns = now.monotonic_ns;
  if (msg.type == goal_t::TYPE_EE_POSE) {
    if (msg.frame_id != kWorldFrame) return "frame_id: '" + msg.frame_id + "', only 'world' is accepted";
    if (msg.n_joints != 0) return "n_joints: must be 0 for a pose goal";
    if (!finite3(msg.p_frame_ee_m)) return "p_frame_ee_m: not finite";
    if (!inside(policy.box, msg.p_frame_ee_m)) return "p_frame_ee_m: outside the goal box";
    if (std::string e = checkQuaternion(msg.quat_frame_ee_wxyz, "quat_frame_ee_wxyz"); !e.empty()) return e;
    if (!(msg.position_tolerance_m > 0.0) || msg.position_tolerance_m > policy.max_position_tolerance_m)
      return "position_tolerance_m: must be in (0, " + std::to_string(policy.max_position_tolerance_m) + "] m";
    if (!(msg.orientation_tolerance_rad > 0.0) || msg.orientation_tolerance_rad > M_PI)
      return "orientation_tolerance_rad: must be in (0, pi]";
    g.p_world_tcp_m = copy3(msg.p_frame_ee_m);
    g.quat_world_tcp_wxyz = normalized4(msg.quat_frame_ee_wxyz);
    g.position_tolerance_m = msg.position_tolerance_m;
    g.orientation_tolerance_rad = msg.orientation_tolerance_rad;
  } else if (msg.type == goal_t::TYPE_JOINT) {
    const int dof = robot.model.dof();
    if (msg.n_joints != dof) return "n_joints: " + std::to_string(msg.n_joints) + ", the robot has " + std::to_string(dof);
    for (int j = 0; j < dof; ++j) {
      const double q = msg.q_rad[static_cast<std::size_t>(j)];
      const model::JointLimits& l = robot.model.joints[static_cast<std::size_t>(j)].limits;
      if (!std::isfinite(q) || q < l.q_min_rad || q > l.q_max_rad)
        return indexed("q_rad", j) + ": not finite or outside the joint limits";
      g.q_rad[static_cast<std::size_t>(j)] = q;
    }
    if (!(msg.joint_tolerance_rad > 0.0) || msg.joint_tolerance_rad > 0.5) return "joint_tolerance_rad: must be in (0, 0.5]";
    g.joint_goal = true;
    g.dof = dof;
    g.joint_tolerance_rad = msg.joint_tolerance_rad;
  } else {
    return "type: " + std::to_string(msg.type) + " is neither TYPE_EE_POSE nor TYPE_JOINT";
  }
  out = g;
  return "";
}

std::string checkCommand(const command_t& msg, bool accept_enable_resume) {
  switch (msg.command) {
    case command_t::COMMAND_DISABLE:
    case command_t::COMMAND_HOLD:
    case command_t::COMMAND_STOP:
      return "";
    case command_t::COMMAND_ENABLE:
    case command_t::COMMAND_RESUME:
      return accept_enable_resume ? "" : "command: ENABLE/RESUME over LCM refused (operator.accept_enable_resume is false)";
    default:
      return "command: " + std::to_string(msg.command) + " is not a COMMAND_*";
  }
}

}  // namespace cosmik::daemon
