#pragma once
// Where the person is about to be. Age inflation only covers the motion since the capture, so a
// forearm swinging across the arm's path would be planned against where it was.
// HumanMotionPredictor fits each capsule endpoint's velocity over the last few frames (least
// squares: one frame pair's 1 cm jitter at 25 Hz would read as 0.35 m/s); the moving capsules go
// to the planner with those velocities, and each rollout stage sees them where they will be
// then. Planner thread only; allocates only when built.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "daemon/inputs/input_frames.hpp"
#include "planner/geometry/primitives.hpp"
#include "planner/mppi/scene.hpp"

namespace cosmik::daemon {

struct HumanPredictionConfig {
  double lookahead_s = 0.3;     ///< how far past now moving capsules are extrapolated, then held; 0 turns prediction off. [s]
  int window_frames = 8;        ///< frames the velocity is fitted over (>= 3)
  double min_speed_m_s = 0.3;   ///< capsules whose endpoints are all slower are held still (1 cm jitter fits as ~0.04 m/s per axis at 25 Hz). [m/s]
  /// Radius growth along the extrapolation, for a person who turns or stops: a fit over
  /// window_frames frames lags a change of direction by about half its window. [m/s]
  double radius_growth_m_s = 0.5;
  /// Radius growth along the extrapolation of a capsule that rests (slower than min_speed_m_s),
  /// for a person who starts to move: the fit sees a limb that lifts from rest only some frames
  /// later, and an arm held over it is then caught from below. 0: a resting capsule stays as
  /// seen. [m/s]
  double rest_radius_growth_m_s = 0.0;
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

  /// Appends the capsules of the newest frame that change along the horizon, as capsules
  /// first_index, first_index + 1, ... of a scene: the moving ones (an endpoint at min_speed_m_s
  /// or faster) with their velocities, growing at radius_growth_m_s, and with a
  /// rest_radius_growth_m_s above 0 the resting ones in place, growing at that. None while
  /// prediction is off or there is no fit. Returns how many.
  int appendPredicted(int first_index, std::vector<mppi::MovingCapsule>& out) const;

  /// How far the scene's moving capsules go on: from the capture, `age_s` before the plan's start,
  /// to lookahead_s past it.
  void setExtrapolation(double age_s, mppi::Scene& scene) const {
    scene.lead_s = age_s > 0.0 ? age_s : 0.0;
    scene.extrapolate_max_s = scene.lead_s + config_.lookahead_s;
  }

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
