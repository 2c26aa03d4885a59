#pragma once
// A robot as the planner sees it: the rigid-body model plus its collision capsules, the
// self-collision pairs worth checking, the TCP frame and the limits URDF cannot hold.
// Loaded from a YAML file (see planner/robots/panda/panda.yaml for the format).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "planner/geometry/primitives.hpp"
#include "planner/model/model_error.hpp"
#include "planner/model/robot_model.hpp"

namespace cosmik::model {

struct LinkCapsule {
  std::string name;
  int body = 0;                        ///< index into RobotModel::bodies
  geometry::Capsule capsule_body;      ///< endpoints in the body frame [m]
};

/// The torque loop's PD gains per joint (control/plan_follower.hpp), dof entries each.
struct JointGains {
  std::vector<double> kp_Nm_rad;   ///< [N m/rad]
  std::vector<double> kd_Nms_rad;  ///< [N m s/rad]
};

struct RobotDescription {
  RobotModel model;                    ///< joint limits include a_max_rad_s2 (and any lower v_max) from the YAML
  std::vector<LinkCapsule> capsules;
  std::vector<std::pair<int, int>> self_pairs;  ///< indices into capsules, first < second
  /// Where the self pairs begin to violate, when the robot gives it; else the planner's safety
  /// margin. Between its own links no estimate's uncertainty needs room. [m]
  std::optional<double> self_collision_margin_m;
  int tcp_frame = 0;                   ///< index into model.frames
  JointGains follower_gains;           ///< gains that track this arm well at 1 kHz
  Eigen::VectorXd ready_pose_rad;      ///< a comfortable pose inside the limits, e.g. an IK seed. [rad]
  std::string urdf_path;               ///< the URDF the model was read from (resolved), e.g. for a plant
  std::string collision_hulls_path;    ///< hull points of the collision meshes (collision_hulls.hpp), or empty
};

/// Reads the robot YAML at `yaml_path`: `urdf` (relative to the YAML's folder unless absolute),
/// `base_link`, `tip_link`, `tcp_frame`, `acceleration_limits_rad_s2` (dof entries, > 0),
/// optional `velocity_limits_rad_s` (dof entries, > 0, at most the URDF's: the arm's working
/// speeds when the URDF gives the motors' top speeds), `ready_pose_rad` (dof entries inside the
/// joint limits), `follower_gains` ({kp_Nm_rad, kd_Nms_rad}, dof entries >= 0 each),
/// `capsules` (list of {name, link, p0, p1, radius}; endpoints in the named URDF link frame),
/// `self_collision_pairs` (list of [capsule name, capsule name] on different bodies), optional
/// `self_collision_margin_m` (>= 0) and optional `collision_hulls` (a hulls file, relative like
/// `urdf`; read by loadCollisionHulls).
/// Throws ModelError "<yaml_path>: <key>: <reason>", e.g.
/// "panda.yaml: capsules[3].radius: must be > 0, got -0.1"; URDF errors come from loadUrdf.
RobotDescription loadRobotDescription(const std::string& yaml_path);

/// The robot's capsules in the world, in robot.capsules order, from a forwardKinematics result
/// (kinematics.hpp). `capsules_world` is resized only if its size differs: once sized, no
/// allocation (the torque loop calls it every cycle).
void placeCapsules(const RobotDescription& robot, const std::vector<Eigen::Isometry3d>& X_world_body,
                   std::vector<geometry::Capsule>& capsules_world);

/// The robot YAML `name_or_path` names: an existing file as given, otherwise the shipped robot
/// NAME (planner/robots/NAME/NAME.yaml under dataDir()). Throws ModelError when neither exists.
std::string robotYaml(const std::string& name_or_path);

/// Path of the default robot YAML (planner/robots/panda/panda.yaml) under dataDir() (data_dir.hpp).
/// Throws ModelError when it is not there.
std::string defaultRobotYaml();

}  // namespace cosmik::model
