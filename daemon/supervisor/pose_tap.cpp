#include "daemon/supervisor/pose_tap.hpp"

#include <cmath>

namespace cosmik::daemon {

bool PoseTap::exchange(const arm::JointCommand& command, arm::JointFeedback& feedback,
                       std::chrono::steady_clock::time_point deadline) {
  const bool ok = arm_.exchange(command, feedback, deadline);
  if (!ok) return ok;
  for (int j = 0; j < n_; ++j)
    if (!feedback.fresh[static_cast<std::size_t>(j)] || !std::isfinite(feedback.q_rad[static_cast<std::size_t>(j)])) return ok;
  Sample& s = poses_.writerSlot();
  s.known = true;
  s.q_rad = feedback.q_rad;
  poses_.publishFromWriter();
  return ok;
}

std::optional<JointPose> PoseTap::newestPoseFromReader() noexcept {
  const Sample& s = poses_.readFromReader();
  if (!s.known) return std::nullopt;
  return s.q_rad;
}

}  // namespace cosmik::daemon
