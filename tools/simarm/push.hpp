#pragma once
// A push on the simulated arm: a constant force on one link for a while, as a person pushing it
// with a stick. cosmik-simarm applies it to the MuJoCo plant (xfrc_applied); the motors and the
// daemon only feel what the arm does.
#include <string>

#include <Eigen/Core>

namespace cosmik::simarm {

struct Push {
  std::string body;                                 ///< the link pushed (a MuJoCo body: a URDF link name)
  Eigen::Vector3d f_world_N = Eigen::Vector3d::Zero();  ///< at the link frame's origin, world frame. [N]
  double at_s = 0.0;                                ///< after the faults' start (run start, or armFaults()). [s]
  double duration_s = 0.0;                          ///< > 0. [s]
};

/// "BODY:FX,FY,FZ:AT_S:DURATION_S", e.g. "panda_link5:0,40,0:1.0:0.6". Throws
/// std::invalid_argument("--push TEXT: why"). The body is checked by the plant (MujocoArm::bodyId).
[[nodiscard]] Push parsePush(const std::string& text);

}  // namespace cosmik::simarm
