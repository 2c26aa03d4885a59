#pragma once
// Recursive Newton-Euler inverse dynamics and the joint-space inertia matrix of a RobotModel
// (fixed base, revolute joints).
// Runs inside the 1 kHz torque loop: with a workspace built for the model and a pre-sized
// output vector, no call here allocates, locks or throws.
#include <vector>

#include <Eigen/Core>

#include "planner/model/robot_model.hpp"

namespace cosmik::model {

/// Scratch memory for inverseDynamics/gravityTorque, sized once for a model's dof.
/// Everything is expressed in the body's own frame.
struct RneaWorkspace {
  struct BodyState {
    Eigen::Matrix3d R_parent_body = Eigen::Matrix3d::Identity();  ///< rotation parent <- body
    Eigen::Vector3d w = Eigen::Vector3d::Zero();     ///< angular velocity [rad/s]
    Eigen::Vector3d wd = Eigen::Vector3d::Zero();    ///< angular acceleration [rad/s^2]
    Eigen::Vector3d a = Eigen::Vector3d::Zero();     ///< origin acceleration incl. -g [m/s^2]
    Eigen::Vector3d f = Eigen::Vector3d::Zero();     ///< force from parent on body [N]
    Eigen::Vector3d n = Eigen::Vector3d::Zero();     ///< moment from parent, about origin [N m]
  };
  RneaWorkspace() = default;
  explicit RneaWorkspace(int dof) : bodies(static_cast<std::size_t>(dof) + 1) {}
  std::vector<BodyState> bodies;  ///< dof + 1 entries, bodies[0] is the base
};

/// tau = M(q) a + C(q, v) v + g(q): the joint torques [N m] that produce joint accelerations
/// `a_rad_s2` [rad/s^2] at positions `q_rad` [rad] and velocities `v_rad_s` [rad/s] under
/// model.gravity_world. Rigid bodies only: joint damping, friction and rotor inertia are not
/// included. All vectors have dof entries; `tau_Nm` is resized only if its size differs, and
/// `ws` must have been built with RneaWorkspace(model.dof()) (it is resized otherwise).
void inverseDynamics(const RobotModel& model, const Eigen::VectorXd& q_rad,
                     const Eigen::VectorXd& v_rad_s, const Eigen::VectorXd& a_rad_s2,
                     Eigen::VectorXd& tau_Nm, RneaWorkspace& ws);

/// g(q): joint torques [N m] that hold the arm still at `q_rad` [rad] against gravity
/// (inverseDynamics with v = a = 0, without the velocity terms' cost). Same allocation rules.
void gravityTorque(const RobotModel& model, const Eigen::VectorXd& q_rad, Eigen::VectorXd& tau_Nm,
                   RneaWorkspace& ws);

/// Scratch memory for massMatrix, sized once for a model's dof: each body's composite rigid body
/// (itself and everything outboard of it), in its own frame.
struct CrbaWorkspace {
  struct Composite {
    Eigen::Matrix3d R_parent_body = Eigen::Matrix3d::Identity();  ///< rotation parent <- body
    double mass_kg = 0.0;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();   ///< first moment of mass about the origin [kg m]
    Eigen::Matrix3d I_o = Eigen::Matrix3d::Zero(); ///< rotational inertia about the origin [kg m^2]
  };
  CrbaWorkspace() = default;
  explicit CrbaWorkspace(int dof) : bodies(static_cast<std::size_t>(dof) + 1) {}
  std::vector<Composite> bodies;  ///< dof + 1 entries, bodies[0] is the base (unused)
};

/// M(q): the joint-space inertia matrix (dof x dof, symmetric positive definite; [kg m^2] for
/// revolute joints) at `q_rad` [rad], by the composite-rigid-body algorithm: the same rigid
/// bodies as inverseDynamics, so M a = inverseDynamics(q, 0, a) - g(q) up to rounding. `M` is
/// resized only if its size differs; `ws` as for RneaWorkspace (built with CrbaWorkspace(dof)).
void massMatrix(const RobotModel& model, const Eigen::VectorXd& q_rad, Eigen::MatrixXd& M,
                CrbaWorkspace& ws);

}  // namespace cosmik::model
