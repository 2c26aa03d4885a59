#pragma once
// Noise-free capsules of a motion script through the default body model, and the geometry the
// script tests assert on.
#include <vector>

#include "daemon/human_input/capsule_builder.hpp"
#include "planner/geometry/segment_distance.hpp"
#include "tools/human/motion_script.hpp"

namespace cosmik::human::testing {

inline Skeleton skeletonAt(const MotionScript& script, double t_s) {
  std::vector<ScriptedPerson> persons;
  script.evaluate(t_s, persons);
  return persons.at(0).keypoints;
}

inline const Eigen::Vector3d& at(const Skeleton& s, human_input::Keypoint k) { return s[static_cast<std::size_t>(k)]; }

inline std::vector<human_input::BodyCapsule> capsulesAt(const MotionScript& script, double t_s) {
  std::vector<ScriptedPerson> persons;
  script.evaluate(t_s, persons);
  human_input::KeypointFrame frame;
  frame.utime = std::chrono::microseconds(static_cast<long>(t_s * 1e6));
  for (const ScriptedPerson& p : persons) {
    human_input::PersonKeypoints& pk = frame.persons.emplace_back();
    pk.person_id = p.person_id;
    for (std::size_t k = 0; k < p.keypoints.size(); ++k) pk.keypoints[k] = {p.keypoints[k], 1.0};
  }
  human_input::CapsuleBuilder builder(human_input::defaultBodyModel());
  std::vector<human_input::BodyCapsule> capsules;
  (void)builder.build(frame, capsules);
  return capsules;
}

/// Signed clearance between a capsule and the segment [q0, q1] (< 0: the segment enters it) [m].
inline double clearance(const human_input::BodyCapsule& c, const Eigen::Vector3d& q0, const Eigen::Vector3d& q1) {
  const auto cp = geometry::closestPointsSegmentSegment(c.p_a_m, c.p_b_m, q0, q1);
  return std::sqrt(cp.distance_sq) - c.radius_m;
}

inline const human_input::BodyCapsule* part(const std::vector<human_input::BodyCapsule>& capsules,
                                            human_input::BodyPart p) {
  for (const auto& c : capsules) {
    if (c.part == p) return &c;
  }
  return nullptr;
}

}  // namespace cosmik::human::testing
