#pragma once
// Body poses at key times, eased in between (smoothstep: zero velocity at every key, as a person
// pauses at the end of each movement), optionally repeating.
#include <vector>

#include "tools/human/motion_script.hpp"

namespace cosmik::human {

struct PoseKey {
  double t_s = 0.0;  ///< key time [s], increasing
  BodyPose pose;
};

class PoseTrack final : public MotionScript {
 public:
  /// `keys` non-empty with increasing times; period_s > 0 repeats keys over [0, period_s)
  /// (the first key should then be at 0 and the last pose equal the first), 0 holds the last pose.
  PoseTrack(std::vector<PoseKey> keys, double period_s);

  [[nodiscard]] BodyPose poseAt(double t_s) const;
  void evaluate(double t_s, std::vector<ScriptedPerson>& out) const override;

 private:
  std::vector<PoseKey> keys_;
  double period_s_;
};

/// Componentwise blend of two poses, w in [0, 1].
[[nodiscard]] BodyPose blend(const BodyPose& a, const BodyPose& b, double w);

}  // namespace cosmik::human
