#include "tools/human/pose_track.hpp"

#include <cmath>
#include <stdexcept>

namespace cosmik::human {

BodyPose blend(const BodyPose& a, const BodyPose& b, double w) {
  BodyPose p;
  p.pelvis_xy_m = (1 - w) * a.pelvis_xy_m + w * b.pelvis_xy_m;
  p.crouch_m = (1 - w) * a.crouch_m + w * b.crouch_m;
  p.lean_rad = (1 - w) * a.lean_rad + w * b.lean_rad;
  p.wrist_left_m = (1 - w) * a.wrist_left_m + w * b.wrist_left_m;
  p.wrist_right_m = (1 - w) * a.wrist_right_m + w * b.wrist_right_m;
  p.elbow_hint_left = (1 - w) * a.elbow_hint_left + w * b.elbow_hint_left;
  return p;
}

PoseTrack::PoseTrack(std::vector<PoseKey> keys, double period_s) : keys_(std::move(keys)), period_s_(period_s) {
  if (keys_.empty()) throw std::invalid_argument("PoseTrack: no keys");
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    if (!(keys_[i].t_s > keys_[i - 1].t_s)) throw std::invalid_argument("PoseTrack: key times must increase");
  }
  if (period_s_ > 0.0 && keys_.back().t_s > period_s_) throw std::invalid_argument("PoseTrack: key after the period");
}

BodyPose PoseTrack::poseAt(double t_s) const {
  if (period_s_ > 0.0) t_s = std::fmod(std::max(t_s, 0.0), period_s_);
  if (t_s <= keys_.front().t_s) return keys_.front().pose;
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    if (t_s < keys_[i].t_s) {
      const double x = (t_s - keys_[i - 1].t_s) / (keys_[i].t_s - keys_[i - 1].t_s);
      return blend(keys_[i - 1].pose, keys_[i].pose, x * x * (3.0 - 2.0 * x));
    }
  }
  return keys_.back().pose;
}

void PoseTrack::evaluate(double t_s, std::vector<ScriptedPerson>& out) const {
  out.resize(1);
  out[0].person_id = 0;
  out[0].keypoints = poseSkeleton(poseAt(t_s));
}

}  // namespace cosmik::human
