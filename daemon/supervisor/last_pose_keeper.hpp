#pragma once
// cosmikd's side of the last known pose: reads it at start for the torque loop's start-pose check
// and writes where the arm is while the daemon runs and after it disabled the motors, so that the
// next start can tell whether the arm is still where it was left. Main thread only.
#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "daemon/supervisor/last_pose.hpp"
#include "daemon/supervisor/pose_tap.hpp"

namespace cosmik::daemon {

class LastPoseKeeper {
 public:
  using Clock = std::chrono::steady_clock;
  /// At most one write per this period while the arm moves; none while it stands still.
  static constexpr std::chrono::milliseconds kWritePeriod{500};
  /// A pose that differs from the one written by less than this on every joint is not written
  /// again: a resting arm costs the disk nothing. Far below the start-pose tolerance. [rad]
  static constexpr double kRewriteThreshold_rad = 1e-3;

  /// Keeps the pose of the robot whose joints are `joint_names` in `path` (empty: nowhere, every
  /// call a no-op), from what `tap` measures. `tap` must outlive the keeper.
  LastPoseKeeper(std::string path, std::vector<std::string> joint_names, PoseTap& tap);

  /// The pose in the file (readLastPose): std::nullopt without a path or a file. Throws
  /// std::invalid_argument when the file is refused (unreadable, malformed, another robot's).
  [[nodiscard]] std::optional<JointPose> load() const;
  /// Every supervision tick: writes the measured pose of the previous tick when kWritePeriod has
  /// passed since the last write and the arm has moved since. Not while `hold_back`, read after
  /// that pose was measured: the torque loop latched a start-pose mismatch that nobody has
  /// acknowledged yet (the file is the evidence). A failed write is logged once per run of
  /// failures and tried again a period later.
  void keepFromMain(Clock::time_point now, bool hold_back);
  /// On shutdown, after the torque thread has stopped and the motors are disabled: writes the
  /// newest measured pose (unless `hold_back`; nothing when the pose was never known).
  void writeFinal(bool hold_back);

  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  /// Writes `pose`; false (logged) when that failed.
  bool write(const JointPose& pose);

  std::string path_;
  std::vector<std::string> joint_names_;
  PoseTap& tap_;
  std::optional<JointPose> seen_;     ///< the tap's newest pose at the previous tick
  std::optional<JointPose> written_;  ///< what the file holds since this run wrote it
  std::optional<Clock::time_point> last_attempt_;  ///< of the last write
  bool failing_ = false;
};

}  // namespace cosmik::daemon
