#pragma once
// Where the person is about to be. The planner treats obstacles as static over its horizon, and
// age inflation only covers the motion since the capture, so a forearm swinging across the
// arm's path is planned against where it was. HumanMotionPredictor fits each capsule endpoint's
// velocity over the last few frames (least squares: one frame pair's 1 cm jitter at 25 Hz would
// read as 0.35 m/s) and places copies of the moving capsules where they will be at that
// velocity, next to the capsules as seen. Planner thread only; allocates only when built.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "daemon/inputs/input_frames.hpp"
#include "planner/geometry/primitives.hpp"
#include "planner/mppi/contact_guard.hpp"

namespace cosmik::daemon {

struct HumanPredictionConfig {
  double lookahead_s = 0.2;     ///< how far past now the copies reach; 0 turns prediction off. [s]
  int copies = 2;               ///< at lookahead_s x k / copies, k = 1..copies: no gap along a fast sweep
  int window_frames = 8;        ///< frames the velocity is fitted over (>= 3)
  double min_speed_m_s = 0.3;   ///< endpoints slower than this get no copy (1 cm jitter fits as ~0.04 m/s per axis at 25 Hz). [m/s]
};

class HumanMotionPredictor {
 public:
  /// Velocities are clamped to `speed_bound_m_s`; frames further apart than `max_gap_s` (the
  /// stale age) start the fit over.
  HumanMotionPredictor(const HumanPredictionConfig& config, double speed_bound_m_s, double max_gap_s);

  /// Takes the newest frame; a frame seen already is ignored. A frame whose capsule list differs
  /// from the previous one's (count or body parts) starts the fit over.
  void observe(const HumanFrame& frame);

  /// Endpoint velocities of capsule i of the newest frame in the world frame. False until
  /// 3 consistent frames are in. [m/s]
  [[nodiscard]] bool velocity(int i, Eigen::Vector3d& v_a_m_s, Eigen::Vector3d& v_b_m_s) const;

  /// Appends the copies of each moving capsule of the newest frame, `since_capture_s` after its
  /// capture plus each copy's lookahead, radii grown by `inflation_m`, until `out` holds
  /// `capacity`. Returns how many were appended.
  int appendPredicted(double since_capture_s, double inflation_m, std::vector<geometry::Capsule>& out,
                      std::size_t capacity) const;

  /// Appends the moving capsules of the newest frame (those that get copies) with their
  /// velocities, as capsules first_index, first_index + 1, ... of a scene. Returns how many.
  int appendMoving(int first_index, std::vector<mppi::MovingCapsule>& out) const;

  /// Frames in the current fit (at most window_frames).
  [[nodiscard]] int framesInFit() const { return count_; }

 private:
  [[nodiscard]] const HumanFrame& frame(int age) const;  ///< 0: newest
  [[nodiscard]] bool sameCapsules(const HumanFrame& a, const HumanFrame& b) const;
  [[nodiscard]] bool moving(std::size_t i) const;
  /// Prediction is on and the newest frame has a fit.
  [[nodiscard]] bool predicting() const { return config_.lookahead_s > 0.0 && count_ >= kMinFrames; }

  static constexpr int kMinFrames = 3;  ///< a slope through fewer says nothing about noise

  HumanPredictionConfig config_;
  double speed_bound_m_s_;
  double max_gap_s_;
  std::vector<HumanFrame> ring_;  ///< window_frames frames; newest at head_
  int head_ = -1;
  int count_ = 0;
  std::vector<Eigen::Vector3d> v_a_m_s_, v_b_m_s_;  ///< fitted for the newest frame
};

}  // namespace cosmik::daemon
