#pragma once
// A scripted person's skeleton: a few pose parameters in, the 17 COCO keypoints out, with fixed
// bone lengths (two-link inverse kinematics places elbows and knees).
#include <array>

#include <Eigen/Core>

#include "daemon/human_input/keypoint_names.hpp"

namespace cosmik::human {

/// Keypoint positions in world, indexed by human_input::Keypoint [m].
using Skeleton = std::array<Eigen::Vector3d, human_input::kKeypointCount>;

/// Body measures of a tall adult (1.80 m). The table top is z = 0, the floor z = -0.75 [m].
struct BodyMeasures {
  double floor_z_m = -0.75;
  double hip_height_m = 0.93;      ///< hip joints above the floor, standing
  double hip_half_width_m = 0.09;
  double shoulder_half_width_m = 0.19;
  double torso_length_m = 0.52;    ///< hip centre to shoulder centre
  double thigh_m = 0.45;
  double shin_m = 0.43;
  double upper_arm_m = 0.33;
  double forearm_m = 0.28;         ///< elbow to wrist
};

/// The person faces -x (their right hand is on +y).
struct BodyPose {
  Eigen::Vector2d pelvis_xy_m{1.05, 0.0};  ///< hip centre, seen from above [m]
  double crouch_m = 0.0;                    ///< hips lowered by bending the knees [m]
  double lean_rad = 0.0;                    ///< torso pitched forward at the hips [rad]
  Eigen::Vector3d wrist_left_m = Eigen::Vector3d::Zero();   ///< target; pulled in to the arm's reach
  Eigen::Vector3d wrist_right_m = Eigen::Vector3d::Zero();  ///< target; pulled in to the arm's reach
  /// Direction the elbows bend towards, for the left arm; the right arm mirrors its y.
  Eigen::Vector3d elbow_hint_left{0.3, -0.5, -1.0};
};

/// Wrist of an arm hanging relaxed from the shoulder, for `pose` as it is otherwise.
[[nodiscard]] Eigen::Vector3d hangingWrist(const BodyPose& pose, bool right, const BodyMeasures& body = {});

/// Shoulder joint centre of `pose`.
[[nodiscard]] Eigen::Vector3d shoulder(const BodyPose& pose, bool right, const BodyMeasures& body = {});

[[nodiscard]] Skeleton poseSkeleton(const BodyPose& pose, const BodyMeasures& body = {});

/// Middle joint of a two-link chain root -> mid -> tip with link lengths l1, l2, bent towards
/// `hint`. A tip out of reach is pulled in along root->tip; `tip` is updated to where it ends up.
[[nodiscard]] Eigen::Vector3d solveTwoLink(const Eigen::Vector3d& root, Eigen::Vector3d& tip, double l1, double l2,
                                           const Eigen::Vector3d& hint);

}  // namespace cosmik::human
