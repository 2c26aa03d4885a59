#include "tools/cli/check_robot.hpp"

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/arm/joint_motor_fit.hpp"
#include "planner/geometry/capsule_capsule.hpp"
#include "planner/model/capsule_coverage.hpp"
#include "planner/model/collision_hulls.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"

namespace cosmik::cli {
namespace {

using model::RobotDescription;

/// Clearance of every capsule pair on different bodies at q: listed pairs first. [m]
struct PairClearance {
  int a = 0, b = 0;
  double clearance_m = 0.0;
  bool listed = false;
};

std::vector<PairClearance> pairClearances(const RobotDescription& robot, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X;
  model::forwardKinematics(robot.model, q, X);
  std::vector<geometry::Capsule> world;
  model::placeCapsules(robot, X, world);
  std::vector<PairClearance> out;
  for (std::size_t a = 0; a < world.size(); ++a)
    for (std::size_t b = a + 1; b < world.size(); ++b) {
      if (robot.capsules[a].body == robot.capsules[b].body) continue;
      PairClearance p{static_cast<int>(a), static_cast<int>(b), geometry::capsuleCapsule(world[a], world[b]).clearance(), false};
      for (const auto& [la, lb] : robot.self_pairs) p.listed = p.listed || (la == p.a && lb == p.b);
      out.push_back(p);
    }
  return out;
}

bool insideLimits(const RobotDescription& robot, const Eigen::VectorXd& q) {
  for (int j = 0; j < robot.model.dof(); ++j) {
    const model::JointLimits& l = robot.model.joints[static_cast<std::size_t>(j)].limits;
    if (q[j] < l.q_min_rad || q[j] > l.q_max_rad) return false;
  }
  return true;
}

/// Prints the pairs in contact at q; throws naming the first listed pair in contact, or, with
/// within_m > 0, the first listed pair closer than within_m (the self pairs' margin at the pose
/// plans start from: every rollout would begin in violation).
void reportSelfPairs(const RobotDescription& robot, const Eigen::VectorXd& q, const char* pose, double within_m,
                     std::FILE* out) {
  const std::vector<PairClearance> pairs = pairClearances(robot, q);
  const auto name = [&](const PairClearance& p) {
    return robot.capsules[static_cast<std::size_t>(p.a)].name + "/" + robot.capsules[static_cast<std::size_t>(p.b)].name;
  };
  const PairClearance* closest = nullptr;
  std::string listed_contacts, other_contacts;
  for (const PairClearance& p : pairs) {
    if (p.listed && (!closest || p.clearance_m < closest->clearance_m)) closest = &p;
    if (p.clearance_m >= 0.0) continue;
    char buf[160];
    std::snprintf(buf, sizeof buf, " %s (%.1f mm deep)", name(p).c_str(), -1e3 * p.clearance_m);
    (p.listed ? listed_contacts : other_contacts) += buf;
  }
  std::fprintf(out, "self-pairs at the %s pose%s:\n", pose, insideLimits(robot, q) ? "" : " (outside the joint limits)");
  std::fprintf(out, "  listed pairs in contact:%s\n", listed_contacts.empty() ? " none" : listed_contacts.c_str());
  if (closest)
    std::fprintf(out, "  closest listed pair: %s, %.1f mm apart\n", name(*closest).c_str(), 1e3 * closest->clearance_m);
  std::fprintf(out, "  not listed, in contact (neighbours around a joint, or pairs the joint ranges keep apart):%s\n",
               other_contacts.empty() ? " none" : other_contacts.c_str());
  for (std::size_t i = 0; i < robot.self_pairs.size(); ++i)
    for (const PairClearance& p : pairs) {
      if (!p.listed || robot.self_pairs[i] != std::pair<int, int>(p.a, p.b) || !insideLimits(robot, q)) continue;
      if (p.clearance_m < 0.0)
        throw std::invalid_argument("self_collision_pairs[" + std::to_string(i) + "]: capsules " + name(p) + " overlap by " +
                                    std::to_string(-1e3 * p.clearance_m) + " mm at the " + pose +
                                    " pose: the planner would see the arm in collision with itself there");
      if (p.clearance_m < within_m)
        throw std::invalid_argument("self_collision_pairs[" + std::to_string(i) + "]: capsules " + name(p) + " are " +
                                    std::to_string(1e3 * p.clearance_m) + " mm apart at the " + pose +
                                    " pose, within the self pairs' margin of " + std::to_string(1e3 * within_m) +
                                    " mm: every plan from there would start in violation (leave the pair out, or give "
                                    "a smaller self_collision_margin_m)");
    }
}

void reportCoverage(const RobotDescription& robot, double tolerance_m, std::FILE* out) {
  if (robot.collision_hulls_path.empty()) {
    std::fprintf(out, "capsule coverage: not checked (the robot YAML names no collision_hulls)\n");
    return;
  }
  const std::vector<model::LinkHull> hulls = model::loadCollisionHulls(robot.collision_hulls_path, robot.model);
  const std::vector<model::LinkCoverage> coverage = model::capsuleCoverage(robot, hulls, tolerance_m);
  std::fprintf(out, "capsule coverage of the collision meshes (%s, tolerance %.1f mm):\n",
               std::filesystem::path(robot.collision_hulls_path).filename().c_str(), 1e3 * tolerance_m);
  std::fprintf(out, "  %-20s %7s %8s %16s %13s\n", "link", "points", "outside", "worst out [mm]", "capsules [l]");
  for (const model::LinkCoverage& c : coverage)
    std::fprintf(out, "  %-20s %7d %8d %16.1f %13.3f\n", c.link.c_str(), c.points, c.outside,
                 std::isinf(c.worst_outside_m) ? INFINITY : 1e3 * c.worst_outside_m, 1e3 * c.capsule_volume_m3);
  // A body that carries mass but neither a hull nor a capsule is not seen at all.
  for (std::size_t b = 1; b < robot.model.bodies.size(); ++b) {
    bool seen = false;
    for (const model::LinkCapsule& c : robot.capsules) seen = seen || c.body == static_cast<int>(b);
    for (const model::LinkHull& h : hulls) seen = seen || h.body == static_cast<int>(b);
    if (!seen && robot.model.bodies[b].mass_kg > 0.0)
      throw std::invalid_argument("capsules: body '" + robot.model.bodies[b].name +
                                  "' has neither a capsule nor collision hull points");
  }
  model::requireCoverage(coverage);
}

void reportMotors(const RobotDescription& robot, const std::string& arm_yaml, bool pd_on_motors, std::FILE* out) {
  const arm::ArmDriverConfig arm = arm::loadArmDriverConfigFile(arm_yaml);
  std::fprintf(out, "joint limits against the motors (%s; joint side = motor side through gear_ratio):\n", arm_yaml.c_str());
  std::fprintf(out, "  %-16s %20s %20s %15s %15s %11s %11s\n", "joint", "q [rad]", "motor p [rad]", "v [rad/s]",
               "motor v", "tau [N m]", "motor t");
  const std::size_t n = std::min(arm.motors.size(), robot.model.joints.size());
  for (std::size_t j = 0; j < n; ++j) {
    const arm::MotorConfig& m = arm.motors[j];
    const model::JointLimits& l = robot.model.joints[j].limits;
    const double pa = m.direction * m.gear_ratio * (l.q_min_rad - m.offset_rad);
    const double pb = m.direction * m.gear_ratio * (l.q_max_rad - m.offset_rad);
    char q[64], p[64];
    std::snprintf(q, sizeof q, "[%.3f, %.3f]", l.q_min_rad, l.q_max_rad);
    std::snprintf(p, sizeof p, "[%.2f, %.2f]/%.1f", std::min(pa, pb), std::max(pa, pb), m.ranges.p_max_rad);
    std::fprintf(out, "  %-16s %20s %20s %15.2f %9.2f/%-5.1f %11.1f %5.1f/%-5.1f\n", robot.model.joints[j].name.c_str(), q, p,
                 l.v_max_rad_s, l.v_max_rad_s * m.gear_ratio, m.ranges.v_max_rad_s, l.tau_max_Nm, l.tau_max_Nm / m.gear_ratio,
                 m.ranges.t_max_nm);
  }
  arm::checkJointLimitsFitMotors(arm, robot.model, "arm");
  // With the PD on the motors the gains travel in the MIT frame: joint side = motor side x gear^2.
  std::string beyond;
  for (std::size_t j = 0; j < n; ++j) {
    const arm::MotorConfig& m = arm.motors[j];
    const double g2 = m.gear_ratio * m.gear_ratio;
    const std::pair<const char*, double> checks[] = {
        {"kp_Nm_rad", robot.follower_gains.kp_Nm_rad[j] - m.ranges.kp_max * g2},
        {"kd_Nms_rad", robot.follower_gains.kd_Nms_rad[j] - m.ranges.kd_max * g2}};
    for (const auto& [key, excess] : checks) {
      if (excess <= 0.0) continue;
      const std::string field = std::string("follower_gains.") + key + "[" + std::to_string(j) + "]";
      const std::string why = field + ": " + std::to_string(excess) + " beyond the motor's MIT " +
                              (key[1] == 'p' ? "kp" : "kd") + " range at the joint (range x gear_ratio^2)";
      if (pd_on_motors) throw std::invalid_argument(why + ": the motor would clamp it");
      beyond += "\n    " + why;
    }
  }
  std::fprintf(out, "  every joint's range, velocity and effort fit its motor\n");
  if (beyond.empty())
    std::fprintf(out, "  the follower gains fit the motors' MIT kp / kd ranges (PD on the host or on the motors)\n");
  else
    std::fprintf(out, "  follower gains beyond the motors' MIT ranges: the PD must run on the host "
                      "(torque_loop.pd_location: host):%s\n", beyond.c_str());
}

}  // namespace

int checkRobot(const CheckRobotArgs& args, std::FILE* out, std::FILE* err) {
  try {
    const std::string yaml = model::robotYaml(args.robot);
    const RobotDescription robot = model::loadRobotDescription(yaml);
    std::fprintf(out, "robot %s: %d joints, %zu capsules, %zu self-pairs, TCP %s\n", yaml.c_str(), robot.model.dof(),
                 robot.capsules.size(), robot.self_pairs.size(),
                 robot.model.frames[static_cast<std::size_t>(robot.tcp_frame)].name.c_str());
    reportCoverage(robot, args.coverage_tolerance_m, out);
    reportSelfPairs(robot, Eigen::VectorXd::Zero(robot.model.dof()), "zero", 0.0, out);
    // Plans start near the ready pose: there no listed pair may lie within its margin.
    reportSelfPairs(robot, robot.ready_pose_rad, "ready",
                    robot.self_collision_margin_m.value_or(mppi::MppiConfig{}.safety_margin_m), out);
    if (args.arm_yaml.empty())
      std::fprintf(out, "motors: not checked (give --arm ARM.yaml)\n");
    else
      reportMotors(robot, args.arm_yaml, args.pd_on_motors, out);
    std::fprintf(out, "OK\n");
    return 0;
  } catch (const std::exception& e) {
    std::fflush(out);
    std::fprintf(err, "check-robot: refused: %s\n", e.what());
    return 1;
  }
}

}  // namespace cosmik::cli
