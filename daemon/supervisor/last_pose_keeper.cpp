#include "daemon/supervisor/last_pose_keeper.hpp"

#include <cmath>
#include <exception>
#include <span>
#include <utility>

#include "daemon/log/log.hpp"

namespace cosmik::daemon {

LastPoseKeeper::LastPoseKeeper(std::string path, std::vector<std::string> joint_names, PoseTap& tap)
    : path_(std::move(path)), joint_names_(std::move(joint_names)), tap_(tap) {}

std::optional<JointPose> LastPoseKeeper::load() const {
  if (path_.empty()) return std::nullopt;
  return readLastPose(path_, joint_names_);
}

void LastPoseKeeper::keepFromMain(Clock::time_point now, bool hold_back) {
  if (path_.empty()) return;
  // The pose seen a tick ago: the torque loop has compared it with the start pose by now, and
  // `hold_back` (read after it) says how that came out.
  const std::optional<JointPose> pose = std::exchange(seen_, tap_.newestPoseFromReader());
  if (!pose || hold_back || (last_attempt_ && now - *last_attempt_ < kWritePeriod)) return;
  if (written_) {
    bool moved = false;
    for (std::size_t j = 0; j < joint_names_.size(); ++j)
      moved = moved || std::abs((*pose)[j] - (*written_)[j]) >= kRewriteThreshold_rad;
    if (!moved) return;
  }
  last_attempt_ = now;  // a failed write too: tried again a period later
  static_cast<void>(write(*pose));
}

void LastPoseKeeper::writeFinal(bool hold_back) {
  if (path_.empty() || hold_back) return;
  if (const std::optional<JointPose> pose = tap_.newestPoseFromReader()) {
    if (write(*pose)) logInfo("main", "last known pose written to %s", path_.c_str());
  }
}

bool LastPoseKeeper::write(const JointPose& pose) {
  try {
    writeLastPose(path_, joint_names_, std::span<const double>(pose.data(), joint_names_.size()));
  } catch (const std::exception& e) {
    if (!failing_) logError("main", "%s (the file keeps the pose written before)", e.what());
    failing_ = true;
    return false;
  }
  if (failing_) logInfo("main", "last known pose written to %s again", path_.c_str());
  failing_ = false;
  written_ = pose;
  return true;
}

}  // namespace cosmik::daemon
