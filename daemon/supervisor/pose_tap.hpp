#pragma once
// The arm as the torque loop sees it: every call goes to the driver unchanged, and the positions
// of each complete feedback are copied out (one wait-free copy) for the main thread, which keeps
// the last known pose (last_pose_keeper.hpp) without reaching into the torque loop's state.
#include <chrono>
#include <optional>

#include "daemon/supervisor/last_pose.hpp"
#include "drivers/arm/arm_io.hpp"
#include "rt/triple_buffer.hpp"

namespace cosmik::daemon {

class PoseTap final : public arm::ArmIo {
 public:
  /// `arm` must outlive the tap.
  explicit PoseTap(arm::ArmIo& arm) : arm_(arm), n_(arm.dof()) {}

  [[nodiscard]] int dof() const override { return n_; }
  /// The driver's exchange; then, when every joint replied with a finite position, publishes the
  /// positions. Torque thread: no allocation, locks or exceptions.
  [[nodiscard]] bool exchange(const arm::JointCommand& command, arm::JointFeedback& feedback,
                              std::chrono::steady_clock::time_point deadline) override;
  bool enableAll(std::chrono::milliseconds timeout) override { return arm_.enableAll(timeout); }
  void disableAll() override { arm_.disableAll(); }
  [[nodiscard]] arm::BusHealth health() const override { return arm_.health(); }

  /// The newest complete pose, std::nullopt before the first. One reader thread (the main thread).
  [[nodiscard]] std::optional<JointPose> newestPoseFromReader() noexcept;

 private:
  struct Sample {
    bool known = false;
    JointPose q_rad{};  ///< [rad]
  };
  arm::ArmIo& arm_;
  const int n_;
  rt::TripleBuffer<Sample> poses_;
};

}  // namespace cosmik::daemon
