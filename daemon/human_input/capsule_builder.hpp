#pragma once
// Turns validated keypoint frames into body capsules with the body model, applying its
// low-confidence policy across frames (hold_last remembers each person's last confident capsules).
#include <chrono>
#include <vector>

#include <Eigen/Core>

#include "daemon/human_input/body_model.hpp"
#include "daemon/human_input/keypoint_frame.hpp"

namespace cosmik::human_input {

/// One capsule of one person, in the keypoint message's frame.
struct BodyCapsule {
  int person_id = 0;
  BodyPart part = 0;
  Eigen::Vector3d p_a_m = Eigen::Vector3d::Zero();  ///< segment endpoint at keypoint a [m]
  Eigen::Vector3d p_b_m = Eigen::Vector3d::Zero();  ///< segment endpoint at keypoint b [m]
  double radius_m = 0.0;
  bool held = false;  ///< a hold_last copy of an earlier capsule, radius inflated
};

/// Per frame: what happened to every (person, segment), and the keypoint validation counts.
struct BuildReport {
  int persons = 0;                 ///< persons with capsules or held segments this frame
  int built = 0;                   ///< segments built from confident keypoints
  int held = 0;                    ///< hold_last: earlier capsule re-used, inflated
  int dropped_low_confidence = 0;  ///< drop policy: a keypoint below min_confidence
  int dropped_no_history = 0;      ///< hold_last, low confidence, never confidently seen
  int dropped_hold_expired = 0;    ///< hold_last, low confidence for longer than hold_max
  KeypointValidation validation;
  [[nodiscard]] int dropped() const { return dropped_low_confidence + dropped_no_history + dropped_hold_expired; }
};

class CapsuleBuilder {
 public:
  /// Throws std::invalid_argument when checkBodyModel(model) reports a problem.
  explicit CapsuleBuilder(BodyModel model);

  /// Replaces `out` with this frame's capsules. A person seen earlier but missing from `frame`
  /// counts as detected with confidence 0 (held, then dropped, under hold_last).
  BuildReport build(const KeypointFrame& frame, std::vector<BodyCapsule>& out);

  /// Forgets every held capsule.
  void reset() { memory_.clear(); }

  [[nodiscard]] const BodyModel& model() const { return model_; }

 private:
  struct LastConfident {
    bool valid = false;
    std::chrono::microseconds utime{0};
    Eigen::Vector3d p_a_m = Eigen::Vector3d::Zero();
    Eigen::Vector3d p_b_m = Eigen::Vector3d::Zero();
  };
  struct PersonMemory {
    int person_id = 0;
    bool in_frame = false;
    std::vector<LastConfident> segments;  ///< indexed like model_.segments
  };

  [[nodiscard]] bool detected(const KeypointObservation& k) const;
  PersonMemory& memoryOf(int person_id);
  void buildSegment(const PersonKeypoints* person, PersonMemory& memory, std::size_t segment,
                    std::chrono::microseconds utime, std::vector<BodyCapsule>& out, BuildReport& report) const;
  void forgetExpired(std::chrono::microseconds utime);

  BodyModel model_;
  std::vector<PersonMemory> memory_;
};

}  // namespace cosmik::human_input
