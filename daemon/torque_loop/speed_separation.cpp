#include "daemon/torque_loop/speed_separation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "planner/geometry/segment_distance.hpp"
#include "planner/model/kinematics.hpp"

namespace cosmik::daemon {
namespace {

/// Step of the forward difference that gives point velocities: small enough that the
/// truncation error (h |v|^2 L / 2, below 1 mm/s at 2.6 rad/s on a 1 m arm) is negligible, large
/// enough that rounding is too. [s]
constexpr double kVelocityStep_s = 1e-4;

Eigen::Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

void requireNonNegative(double value, const char* key) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("speed_separation.") + key + ": must be finite and >= 0");
}

void requirePositive(double value, const char* key) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("speed_separation.") + key + ": must be finite and > 0");
}

}  // namespace

SpeedSeparationMonitor::SpeedSeparationMonitor(const model::RobotDescription& robot,
                                               const SpeedSeparationConfig& config)
    : robot_(robot), config_(config) {
  requireNonNegative(config.human_speed_m_s, "human_speed_m_s");
  requireNonNegative(config.reaction_time_s, "reaction_time_s");
  requirePositive(config.stopping_time_s, "stopping_time_s");
  requireNonNegative(config.stopping_distance_m, "stopping_distance_m");
  requireNonNegative(config.intrusion_distance_m, "intrusion_distance_m");
  requireNonNegative(config.position_uncertainty_m, "position_uncertainty_m");
  requireNonNegative(config.slowdown_time_s, "slowdown_time_s");
  requireNonNegative(config.collaborative_distance_m, "collaborative_distance_m");
  requirePositive(config.collaborative_speed_m_s, "collaborative_speed_m_s");
  requirePositive(config.zone_deceleration_m_s2, "zone_deceleration_m_s2");
  requirePositive(config.resume_time_s, "resume_time_s");
  const std::size_t bodies = robot.model.bodies.size();
  const std::size_t capsules = robot.capsules.size();
  X_world_body_.resize(bodies);
  X_moved_.resize(bodies);
  capsules_world_.resize(capsules);
  capsules_moved_.resize(capsules);
  q_moved_.setZero(robot.model.dof());
  for (RobotMotion* m : {&measured_, &path_}) {
    m->v_p0.assign(capsules, Eigen::Vector3d::Zero());
    m->v_p1.assign(capsules, Eigen::Vector3d::Zero());
    m->omega.assign(capsules, 0.0);
  }
}

void SpeedSeparationMonitor::setHumans(const HumanFrame& frame) noexcept {
  n_humans_ = std::clamp(frame.n, 0, kMaxHumanCapsules);
  capture_ns_ = frame.capture_ns;
  for (int i = 0; i < n_humans_; ++i) {
    const WorldCapsule& c = frame.capsules[static_cast<std::size_t>(i)];
    humans_[static_cast<std::size_t>(i)] = {vec(c.p_a_m), vec(c.p_b_m), c.radius_m};
  }
}

double SpeedSeparationMonitor::protectiveSeparation(double speed_m_s, double approach_m_s) const noexcept {
  const SpeedSeparationConfig& c = config_;
  const double v = std::max(0.0, speed_m_s);
  const double v_r = std::max(0.0, approach_m_s);
  const double t_s = c.stopping_time_s * v / c.collaborative_speed_m_s;
  const double b = c.stopping_distance_m * (v_r / c.collaborative_speed_m_s) * (v_r / c.collaborative_speed_m_s);
  return c.human_speed_m_s * (c.reaction_time_s + t_s) + v_r * c.reaction_time_s + b + c.intrusion_distance_m +
         c.position_uncertainty_m;
}

// At scale s the point moves at s w, s a of it towards the person, and must keep
//   d - S_p(s w, s a) - s a+ T_band >= 0,  i.e.  c0 - k1 s - k2 s^2 >= 0
// with c0 = d - v_h T_r - C - Z, k1 = v_h T_s w / v_c + a+ (T_r + T_band), k2 = B (a+ / v_c)^2:
// a concave quadratic, decreasing for s >= 0, so the answer is its positive root.
double SpeedSeparationMonitor::separationScale(double separation_m, double speed_m_s, double approach_m_s) const noexcept {
  const SpeedSeparationConfig& c = config_;
  // A point moving away from the person (or along them) only gains separation: it may keep
  // going, which is how the arm yields to someone coming at it. The zone's speed cap still holds.
  if (!(approach_m_s > 0.0)) return 1.0;
  const double c0 = separation_m - protectiveSeparation(0.0, 0.0);
  if (!(c0 > 0.0)) return 0.0;
  const double a = approach_m_s;
  const double k1 = c.human_speed_m_s * c.stopping_time_s * speed_m_s / c.collaborative_speed_m_s +
                    a * (c.reaction_time_s + c.slowdown_time_s);
  const double k2 = c.stopping_distance_m * (a / c.collaborative_speed_m_s) * (a / c.collaborative_speed_m_s);
  double s = 1.0;
  if (k2 > 1e-12) {
    s = (-k1 + std::sqrt(k1 * k1 + 4.0 * k2 * c0)) / (2.0 * k2);
  } else if (k1 > 1e-12) {
    s = c0 / k1;
  }
  return std::clamp(s, 0.0, 1.0);
}

double SpeedSeparationMonitor::zoneScale(double separation_m, double speed_m_s) const noexcept {
  const SpeedSeparationConfig& c = config_;
  if (!(speed_m_s > 1e-9)) return 1.0;
  const double beyond_m = std::max(0.0, separation_m - c.collaborative_distance_m);
  const double allowed_m_s =
      std::sqrt(c.collaborative_speed_m_s * c.collaborative_speed_m_s + 2.0 * c.zone_deceleration_m_s2 * beyond_m);
  return std::min(1.0, allowed_m_s / speed_m_s);
}

void SpeedSeparationMonitor::placeRobot(const Eigen::VectorXd& q_rad) noexcept {
  model::forwardKinematics(robot_.model, q_rad, X_world_body_);
  model::placeCapsules(robot_, X_world_body_, capsules_world_);
  p_tcp_ = model::framePose(robot_.model, X_world_body_, robot_.tcp_frame).translation();
}

void SpeedSeparationMonitor::robotMotion(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& v_rad_s,
                                         RobotMotion& out) noexcept {
  q_moved_ = q_rad + kVelocityStep_s * v_rad_s;
  model::forwardKinematics(robot_.model, q_moved_, X_moved_);
  model::placeCapsules(robot_, X_moved_, capsules_moved_);
  for (std::size_t i = 0; i < robot_.capsules.size(); ++i) {
    const auto body = static_cast<std::size_t>(robot_.capsules[i].body);
    out.v_p0[i] = (capsules_moved_[i].p0 - capsules_world_[i].p0) / kVelocityStep_s;
    out.v_p1[i] = (capsules_moved_[i].p1 - capsules_world_[i].p1) / kVelocityStep_s;
    const Eigen::AngleAxisd turn(X_moved_[body].linear() * X_world_body_[body].linear().transpose());
    out.omega[i] = std::abs(turn.angle()) / kVelocityStep_s;
  }
  out.v_tcp = (model::framePose(robot_.model, X_moved_, robot_.tcp_frame).translation() - p_tcp_) / kVelocityStep_s;
}

const SeparationReading& SpeedSeparationMonitor::evaluate(const Eigen::VectorXd& q_rad, const Eigen::VectorXd& v_rad_s,
                                                          const Eigen::VectorXd& v_path_rad_s, std::int64_t t_ns) noexcept {
  reading_ = SeparationReading{};
  if (!config_.enabled || n_humans_ == 0) return reading_;
  placeRobot(q_rad);
  robotMotion(q_rad, v_rad_s, measured_);
  robotMotion(q_rad, v_path_rad_s, path_);
  // The person may have moved this far towards the arm since the capture.
  const double moved_m = config_.human_speed_m_s * std::max(0.0, static_cast<double>(t_ns - capture_ns_) * 1e-9);
  const double zone_m = config_.collaborative_distance_m;

  // The speed the collaborative limit counts: all of it, or without the part straight away from
  // the person (direction n) when retreat is exempt.
  const auto counted = [&](const Eigen::Vector3d& v, const Eigen::Vector3d& n) {
    if (config_.cap_retreat) return v.norm();
    return (v - std::min(0.0, v.dot(n)) * n).norm();
  };
  double allowed = 1.0;
  double closest_speed = 0.0, closest_approach = 0.0;            // measured, for the reading
  double closest_path_speed = 0.0, closest_path_approach = 0.0;  // along the path at pace 1
  for (std::size_t i = 0; i < capsules_world_.size(); ++i) {
    const geometry::Capsule& r = capsules_world_[i];
    // Any point of the capsule's surface moves at most this fast (axis point plus radius x omega).
    const double measured_max =
        std::max(measured_.v_p0[i].norm(), measured_.v_p1[i].norm()) + r.radius * measured_.omega[i];
    for (int k = 0; k < n_humans_; ++k) {
      const geometry::Capsule& h = humans_[static_cast<std::size_t>(k)];
      const geometry::SegmentClosestPoints cp = geometry::closestPointsSegmentSegment(r.p0, r.p1, h.p0, h.p1);
      const double axis_m = std::sqrt(cp.distance_sq);
      const double separation = axis_m - r.radius - h.radius - moved_m;
      // Towards the person; the surface point's rotation about the axis has no component along it.
      const Eigen::Vector3d n = axis_m > 1e-9 ? Eigen::Vector3d((cp.q - cp.p) / axis_m) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d v_path = (1.0 - cp.s) * path_.v_p0[i] + cp.s * path_.v_p1[i];
      const Eigen::Vector3d v_meas = (1.0 - cp.s) * measured_.v_p0[i] + cp.s * measured_.v_p1[i];
      // Coincident axes: take the whole speed as approach.
      const double path_approach = axis_m > 1e-9 ? v_path.dot(n) : v_path.norm();
      const double path_max = std::max(counted(path_.v_p0[i], n), counted(path_.v_p1[i], n)) + r.radius * path_.omega[i];
      allowed = std::min(allowed, zoneScale(separation, path_max));
      if (separation < reading_.separation_m) {
        reading_.separation_m = separation;
        closest_speed = v_meas.norm();
        closest_approach = axis_m > 1e-9 ? v_meas.dot(n) : v_meas.norm();
        closest_path_speed = v_path.norm();
        closest_path_approach = path_approach;
      }
      if (separation <= zone_m) reading_.near_person_speed_m_s = std::max(reading_.near_person_speed_m_s, measured_max);
    }
  }
  // The TCP, wherever the capsules put it: the tool is what comes closest to a person's hands.
  for (int k = 0; k < n_humans_; ++k) {
    const geometry::Capsule& h = humans_[static_cast<std::size_t>(k)];
    const double t = geometry::closestParameterPointSegment(p_tcp_, h.p0, h.p1);
    const Eigen::Vector3d to_person = h.p0 + t * (h.p1 - h.p0) - p_tcp_;
    const double axis_m = to_person.norm();
    const double separation = axis_m - h.radius - moved_m;
    const Eigen::Vector3d n = axis_m > 1e-9 ? Eigen::Vector3d(to_person / axis_m) : Eigen::Vector3d::Zero();
    allowed = std::min(allowed, zoneScale(separation, counted(path_.v_tcp, n)));
    if (separation <= zone_m) reading_.near_person_speed_m_s = std::max(reading_.near_person_speed_m_s, measured_.v_tcp.norm());
  }
  // S_p bounds how fast the separation, the smallest distance, may shrink: the closest pair's
  // approach. Farther pairs may close in until they are the closest; a motion that takes the
  // closest point away from the person (yielding to them) is never held back by a farther one.
  allowed = std::min(allowed, separationScale(reading_.separation_m, closest_path_speed, closest_path_approach));
  reading_.approach_speed_m_s = closest_approach;
  reading_.protective_separation_m = protectiveSeparation(closest_speed, closest_approach);
  reading_.allowed_scale = allowed;
  return reading_;
}

}  // namespace cosmik::daemon
