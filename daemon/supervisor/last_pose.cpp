#include "daemon/supervisor/last_pose.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "planner/config/yaml_map.hpp"

namespace cosmik::daemon {
namespace {

constexpr const char* kHeader =
    "# The arm's last known joint positions [rad], written by cosmikd while it runs and after it\n"
    "# disabled the motors. At its next start the first feedback must agree with them\n"
    "# (safety.plausibility.start_pose_tolerance_rad). Delete this file only once the arm is known\n"
    "# to be where its encoders say.\n";

std::string listed(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return "[" + s + "]";
}

/// Removes the partial file and throws with the reason in errno.
[[noreturn]] void failWrite(const std::string& partial, const char* step) {
  const int e = errno;
  std::remove(partial.c_str());
  throw std::runtime_error(partial + ": cannot write the last known pose (" + step + "): " + std::strerror(e));
}

}  // namespace

std::optional<JointPose> readLastPose(const std::string& path, std::span<const std::string> joint_names) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) && !ec) return std::nullopt;
  const config::YamlMap top = config::YamlMap::loadFile(path);
  top.rejectUnknown({"q_rad"});
  top.require("q_rad");
  const config::YamlMap q = top.map("q_rad");
  const std::vector<std::string> in_file = q.keys();
  const std::vector<std::string> robot(joint_names.begin(), joint_names.end());
  if (in_file != robot)
    q.fail("the joints " + listed(in_file) + " are not this robot's " + listed(robot) +
           ": a pose of another robot or arm configuration; delete the file once the arm is known to be where "
           "its encoders say");
  JointPose pose{};
  for (std::size_t j = 0; j < robot.size(); ++j) pose[j] = q.number(robot[j].c_str());
  return pose;
}

void writeLastPose(const std::string& path, std::span<const std::string> joint_names, std::span<const double> q_rad) {
  if (q_rad.size() != joint_names.size() || joint_names.size() > static_cast<std::size_t>(arm::kMaxJoints))
    throw std::invalid_argument(path + ": " + std::to_string(q_rad.size()) + " positions for " +
                                std::to_string(joint_names.size()) + " joints");
  for (double q : q_rad)
    if (!std::isfinite(q)) throw std::invalid_argument(path + ": a last known pose must be finite");
  const std::string partial = path + ".partial";
  std::FILE* out = std::fopen(partial.c_str(), "w");
  if (out == nullptr) failWrite(partial, "open");
  bool ok = std::fputs(kHeader, out) >= 0 && std::fputs("q_rad:\n", out) >= 0;
  for (std::size_t j = 0; ok && j < joint_names.size(); ++j)
    ok = std::fprintf(out, "  %s: %.9f\n", joint_names[j].c_str(), q_rad[j]) > 0;
  // Synced before the rename: after a power loss the file holds the old pose or the new one, whole.
  ok = ok && std::fflush(out) == 0 && ::fsync(::fileno(out)) == 0;
  if (!ok) {
    const int e = errno;
    std::fclose(out);
    errno = e;
    failWrite(partial, "write");
  }
  if (std::fclose(out) != 0) failWrite(partial, "close");
  if (std::rename(partial.c_str(), path.c_str()) != 0) failWrite(partial, "rename");
}

}  // namespace cosmik::daemon
