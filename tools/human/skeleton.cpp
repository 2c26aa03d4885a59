#include "tools/human/skeleton.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace cosmik::human {
namespace {

using K = human_input::Keypoint;

void set(Skeleton& s, K k, const Eigen::Vector3d& p) { s[static_cast<std::size_t>(k)] = p; }

Eigen::Vector3d hipCentre(const BodyPose& pose, const BodyMeasures& body) {
  return {pose.pelvis_xy_m.x(), pose.pelvis_xy_m.y(), body.floor_z_m + body.hip_height_m - pose.crouch_m};
}

Eigen::Vector3d shoulderCentre(const BodyPose& pose, const BodyMeasures& body) {
  // Facing -x: leaning forward moves the shoulders towards -x.
  return hipCentre(pose, body) +
         body.torso_length_m * Eigen::Vector3d(-std::sin(pose.lean_rad), 0.0, std::cos(pose.lean_rad));
}

Eigen::Vector3d side(bool right) { return {0.0, right ? 1.0 : -1.0, 0.0}; }

}  // namespace

Eigen::Vector3d solveTwoLink(const Eigen::Vector3d& root, Eigen::Vector3d& tip, double l1, double l2,
                             const Eigen::Vector3d& hint) {
  Eigen::Vector3d to_tip = tip - root;
  double d = to_tip.norm();
  const Eigen::Vector3d u = d > 1e-9 ? Eigen::Vector3d(to_tip / d) : Eigen::Vector3d(0, 0, -1);
  // Keep a millimetre from full stretch and from full fold so the bend direction stays defined.
  d = std::clamp(d, std::abs(l1 - l2) + 1e-3, l1 + l2 - 1e-3);
  tip = root + d * u;
  const double along = (l1 * l1 - l2 * l2 + d * d) / (2.0 * d);
  const double out = std::sqrt(std::max(l1 * l1 - along * along, 0.0));
  Eigen::Vector3d n = hint - hint.dot(u) * u;
  if (n.norm() < 1e-9) n = u.unitOrthogonal();
  return root + along * u + out * n.normalized();
}

Eigen::Vector3d shoulder(const BodyPose& pose, bool right, const BodyMeasures& body) {
  return shoulderCentre(pose, body) + body.shoulder_half_width_m * side(right);
}

Eigen::Vector3d hangingWrist(const BodyPose& pose, bool right, const BodyMeasures& body) {
  // Slightly forward and out of the hips, elbows a little bent.
  return shoulder(pose, right, body) + Eigen::Vector3d(-0.03, right ? 0.03 : -0.03, -0.57);
}

Skeleton poseSkeleton(const BodyPose& pose, const BodyMeasures& body) {
  Skeleton s{};
  const Eigen::Vector3d hip_c = hipCentre(pose, body);
  const Eigen::Vector3d sh_c = shoulderCentre(pose, body);
  // The head stays upright above the shoulders, looking at the table.
  set(s, K::kNose, sh_c + Eigen::Vector3d(-0.09, 0.0, 0.20));
  set(s, K::kLeftEye, sh_c + Eigen::Vector3d(-0.07, -0.035, 0.235));
  set(s, K::kRightEye, sh_c + Eigen::Vector3d(-0.07, 0.035, 0.235));
  set(s, K::kLeftEar, sh_c + Eigen::Vector3d(0.0, -0.075, 0.21));
  set(s, K::kRightEar, sh_c + Eigen::Vector3d(0.0, 0.075, 0.21));
  for (const bool right : {false, true}) {
    const Eigen::Vector3d sh = shoulder(pose, right, body);
    Eigen::Vector3d wrist = right ? pose.wrist_right_m : pose.wrist_left_m;
    const Eigen::Vector3d hint(pose.elbow_hint_left.x(), right ? -pose.elbow_hint_left.y() : pose.elbow_hint_left.y(),
                               pose.elbow_hint_left.z());
    const Eigen::Vector3d elbow = solveTwoLink(sh, wrist, body.upper_arm_m, body.forearm_m, hint);
    set(s, right ? K::kRightShoulder : K::kLeftShoulder, sh);
    set(s, right ? K::kRightElbow : K::kLeftElbow, elbow);
    set(s, right ? K::kRightWrist : K::kLeftWrist, wrist);

    const Eigen::Vector3d hip = hip_c + body.hip_half_width_m * side(right);
    Eigen::Vector3d ankle(pose.pelvis_xy_m.x() + 0.02, hip.y() + (right ? 0.01 : -0.01), body.floor_z_m + 0.08);
    const Eigen::Vector3d knee = solveTwoLink(hip, ankle, body.thigh_m, body.shin_m, Eigen::Vector3d(-1, 0, 0));
    set(s, right ? K::kRightHip : K::kLeftHip, hip);
    set(s, right ? K::kRightKnee : K::kLeftKnee, knee);
    set(s, right ? K::kRightAnkle : K::kLeftAnkle, ankle);
  }
  return s;
}

}  // namespace cosmik::human
