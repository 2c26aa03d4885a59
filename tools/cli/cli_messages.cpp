#include "tools/cli/cli_messages.hpp"

#include <unistd.h>

#include <cmath>
#include <stdexcept>

#include "cosmik/operator_auth_t.hpp"

namespace cosmik::cli {
namespace {

void requireFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::invalid_argument(what + ": must be finite");
}

void requirePositive(double v, const std::string& what) {
  if (!(std::isfinite(v) && v > 0.0)) throw std::invalid_argument(what + ": must be > 0, got " + std::to_string(v));
}

}  // namespace

goal_t makePoseGoal(const PoseGoalArgs& args, std::int64_t utime_us) {
  for (int i = 0; i < 3; ++i) requireFinite(args.p_world_ee_m[static_cast<std::size_t>(i)], "goal pose X Y Z");
  double norm_sq = 0.0;
  for (double q : args.quat_world_ee_wxyz) {
    requireFinite(q, "--quat");
    norm_sq += q * q;
  }
  if (norm_sq < 1e-12) throw std::invalid_argument("--quat: must not be zero");
  requirePositive(args.position_tolerance_m, "--tol-m");
  requirePositive(args.orientation_tolerance_rad, "--tol-rad");
  goal_t g;
  g.utime = utime_us;
  g.goal_id = args.goal_id;
  g.type = goal_t::TYPE_EE_POSE;
  g.frame_id = "world";
  for (std::size_t i = 0; i < 3; ++i) g.p_frame_ee_m[i] = args.p_world_ee_m[i];
  const double norm = std::sqrt(norm_sq);
  for (std::size_t i = 0; i < 4; ++i) g.quat_frame_ee_wxyz[i] = args.quat_world_ee_wxyz[i] / norm;
  g.position_tolerance_m = args.position_tolerance_m;
  g.orientation_tolerance_rad = args.orientation_tolerance_rad;
  g.n_joints = 0;
  g.joint_tolerance_rad = 0.0;
  return g;
}

goal_t makeJointGoal(const JointGoalArgs& args, std::int64_t utime_us) {
  if (args.q_rad.empty() || args.q_rad.size() > static_cast<std::size_t>(goal_t::MAX_JOINTS))
    throw std::invalid_argument("goal joints: expected 1.." + std::to_string(+goal_t::MAX_JOINTS) + " angles, got " +
                                std::to_string(args.q_rad.size()));
  for (double q : args.q_rad) requireFinite(q, "goal joints Q");
  requirePositive(args.joint_tolerance_rad, "--tol-rad");
  goal_t g;
  g.utime = utime_us;
  g.goal_id = args.goal_id;
  g.type = goal_t::TYPE_JOINT;
  g.frame_id = "world";
  for (double& p : g.p_frame_ee_m) p = 0.0;
  g.quat_frame_ee_wxyz[0] = 1.0;
  for (std::size_t i = 1; i < 4; ++i) g.quat_frame_ee_wxyz[i] = 0.0;
  g.position_tolerance_m = 0.0;
  g.orientation_tolerance_rad = 0.0;
  g.n_joints = static_cast<std::int32_t>(args.q_rad.size());
  g.q_rad = args.q_rad;
  g.joint_tolerance_rad = args.joint_tolerance_rad;
  return g;
}

std::optional<std::int8_t> commandFromName(std::string_view name) {
  if (name == "enable") return +command_t::COMMAND_ENABLE;
  if (name == "disable") return +command_t::COMMAND_DISABLE;
  if (name == "hold") return +command_t::COMMAND_HOLD;
  if (name == "stop") return +command_t::COMMAND_STOP;
  if (name == "resume") return +command_t::COMMAND_RESUME;
  return std::nullopt;
}

command_t makeCommand(std::int8_t command, std::int64_t utime_us) {
  command_t c;
  c.utime = utime_us;
  c.command = command;
  return c;
}

std::string clientName() {
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  const std::string name = std::string("cosmik-cli@") + (host[0] != '\0' ? host : "unknown");
  return name.substr(0, static_cast<std::size_t>(operator_auth_t::MAX_STRING_LENGTH));
}

}  // namespace cosmik::cli
