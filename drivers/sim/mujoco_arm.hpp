#pragma once
// MuJoCo plant of the arm: the simulated "real robot" for tests, benchmarks and cosmik-simarm.
// Torque in, joint state out, one 1 kHz step per call. The plant deliberately differs from the
// rigid-body model the controller uses (joint damping, friction loss, rotor inertia), so a
// controller that only works with a perfect model fails here.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "planner/geometry/primitives.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/model/robot_model.hpp"

struct mjModel_;
struct mjData_;

namespace cosmik::sim {

class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Collision geometry that makes real MuJoCo contacts: the robot's capsules against static boxes.
/// Both empty (the default): the arm has no geoms and touches nothing.
struct PlantContacts {
  /// The robot's collision capsules (RobotDescription::capsules: endpoints in the body frames of
  /// the model given to MujocoArm). They touch only the obstacles, never each other.
  std::vector<model::LinkCapsule> capsules;
  /// Static boxes, world frame (X_frame_box: pose of the box in the world). [m]
  std::vector<geometry::Box> obstacles;
  [[nodiscard]] bool empty() const { return capsules.empty() && obstacles.empty(); }
};

/// What the plant has that the rigid-body model does not. Per-joint vectors have dof entries, or
/// are empty for "none". A simulated arm's config gives its own (`plant:`, plant_yaml.hpp).
///
/// Defaults (a 7-joint arm on harmonic drives, the simulated arm of daemon/cosmikd_sim.yaml):
/// identified harmonic-drive friction (Gaz et al. 2019) saturates at 0.3-1.3 N m per joint with a
/// steep slope around zero velocity; a friction loss of 0.3 N m on the big joints and 0.15 N m
/// on the wrist plus a viscous 0.3 / 0.1 N m s/rad is of that order without copying the exact
/// curve. The rotor inertia reflected through the harmonic drives (~1e-5 kg m^2 rotor x ~100^2
/// gear ratio) is of order 0.05 kg m^2; with one value for all joints it is a large relative
/// error on the wrist (link inertia ~0.01 kg m^2), which is the point: feedback has to absorb it.
struct PlantConfig {
  double timestep_s = 0.001;  ///< integration step, one step() call. Unit: [s]
  std::vector<double> damping_Nms_rad{0.3, 0.3, 0.3, 0.3, 0.1, 0.1, 0.1};  ///< viscous [N m s/rad]
  std::vector<double> frictionloss_Nm{0.3, 0.3, 0.3, 0.3, 0.15, 0.15, 0.15};  ///< dry friction [N m]
  std::vector<double> armature_kgm2{0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05};  ///< reflected rotor inertia [kg m^2]
  /// Where a simulated arm's process starts (cosmik-simarm without --q0), dof entries; empty: its
  /// own default. MujocoArm itself starts where reset() puts it. Unit: [rad]
  std::vector<double> q0_rad;
  /// Collision geoms and obstacles (none by default). They change no mass or inertia: bodies keep
  /// the URDF's, bit for bit.
  PlantContacts contacts;
};

/// One arm in MuJoCo 2.2.2, loaded from the same URDF as the model. No geoms, so no contacts,
/// unless PlantConfig::contacts gives some: 2.2.2 has no model-editing API, so the loaded URDF is
/// saved as MJCF, the capsules (contype 1, conaffinity 0: never each other) and boxes (contype 0,
/// conaffinity 1) are written into it, it is loaded again, and the URDF's kinematic and inertial
/// parameters are copied over the reloaded ones (the saved MJCF rounds them to 6 digits).
/// Integrator: implicit-in-velocity. 2.2.2 has no `implicitfast`; semi-implicit Euler treats
/// joint damping explicitly and is stable only while damping * dt / (inertia + armature) < 2,
/// which would cap the damping a config may ask for (and a plant with stiff damping is exactly
/// what a robustness test wants), while `implicit` integrates damping and the other
/// velocity-dependent forces implicitly and stays stable for any damping.
///
/// Thread use: one thread owns an instance. step(), q(), v(), time_s(), the counters, the contact
/// accessors and the external forces do not allocate, lock or throw.
class MujocoArm {
 public:
  /// Loads `urdf_path` (which must have `<mujoco><compiler fusestatic="false"/></mujoco>` or
  /// otherwise keep every joint), maps `model`'s joints by name, and takes the effort limits
  /// from `model`. Throws SimError when MuJoCo rejects the file, a joint is missing or not a
  /// hinge, MuJoCo has extra degrees of freedom, a config vector has the wrong size, or a
  /// capsule or box of config.contacts is malformed (or on a body MuJoCo does not have).
  MujocoArm(const std::string& urdf_path, const model::RobotModel& model, PlantConfig config = {});
  ~MujocoArm();
  MujocoArm(const MujocoArm&) = delete;
  MujocoArm& operator=(const MujocoArm&) = delete;

  /// Puts the arm at `q0_rad` [rad] at rest (v = 0), time 0, torque 0, no external force, no
  /// contact. Counters are kept.
  void reset(const Eigen::VectorXd& q0_rad);

  /// Applies `tau_Nm` [N m] (dof entries) for one timestep and advances the simulation.
  /// Each entry is clamped to +-tau_max of its joint (counted in clampCount()); a non-finite
  /// entry is replaced by 0 (counted in nonFiniteCount()). External forces (setExternalForce)
  /// act at their points on the pose at the start of the step.
  void step(const Eigen::VectorXd& tau_Nm);

  // ---- contacts (PlantConfig::contacts) ---------------------------------------------------------
  /// Total contact force the obstacles exerted on the robot during the last step, world frame. [N]
  [[nodiscard]] const Eigen::Vector3d& contactForce_world() const { return contact_force_world_N_; }
  /// Its magnitude. [N]
  [[nodiscard]] double contactForce_N() const { return contact_force_world_N_.norm(); }
  /// Some robot geom touched an obstacle in the last step.
  [[nodiscard]] bool inContact() const { return contact_count_ > 0; }

  // ---- external forces (a push on a link, for tests) -------------------------------------------
  /// MuJoCo's index of the body named `body_name` (a URDF link). Throws SimError when there is none.
  [[nodiscard]] int bodyId(const std::string& body_name) const;
  /// From the next step on, a constant force `f_world_N` [N] (world frame) acts on body `body`
  /// (bodyId()) at the point that is at `p_world_m` [m] now and moves with the body. Replaces
  /// that body's previous force; reset() and clearExternalForces() remove all. An unknown body
  /// or non-finite entries are ignored.
  void setExternalForce(int body, const Eigen::Vector3d& f_world_N, const Eigen::Vector3d& p_world_m) noexcept;
  /// The same at the origin of `body`'s frame (cosmik-simarm's --push).
  void setExternalForceAtOrigin(int body, const Eigen::Vector3d& f_world_N) noexcept;
  void clearExternalForces() noexcept;

  /// Called at the end of every step() on the stepping thread, with the arm after the step, to
  /// record what the step produced (cosmik-simarm's contact log). Like step(), it must not
  /// allocate, lock or block.
  using StepObserver = void (*)(void* context, const MujocoArm& arm) noexcept;
  /// Installs `observer` (nullptr: none). Not while another thread steps.
  void setStepObserver(StepObserver observer, void* context) noexcept {
    observer_ = observer;
    observer_context_ = context;
  }

  [[nodiscard]] const Eigen::VectorXd& q() const { return q_rad_; }   ///< joint positions [rad]
  [[nodiscard]] const Eigen::VectorXd& v() const { return v_rad_s_; } ///< joint velocities [rad/s]
  /// The torque actually applied in the last step, after clamping. Unit: [N m]
  [[nodiscard]] const Eigen::VectorXd& appliedTorque() const { return tau_applied_Nm_; }
  [[nodiscard]] double time_s() const;                                ///< simulated time [s]
  [[nodiscard]] int dof() const { return static_cast<int>(qpos_adr_.size()); }
  [[nodiscard]] double timestep_s() const;
  /// Number of joint torque entries clamped to the effort limit, over all steps.
  [[nodiscard]] std::int64_t clampCount() const { return clamp_count_; }
  /// Number of non-finite joint torque entries replaced by 0, over all steps.
  [[nodiscard]] std::int64_t nonFiniteCount() const { return nonfinite_count_; }

 private:
  void readState();
  /// Sums the contact forces of the last step into contact_force_world_N_.
  void readContacts();
  /// xfrc_applied from the external forces at the current pose.
  void applyExternalForces();

  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::vector<int> qpos_adr_;   ///< per model joint: index into qpos
  std::vector<int> dof_adr_;    ///< per model joint: index into qvel / qfrc_applied
  Eigen::VectorXd tau_max_Nm_;
  Eigen::VectorXd q_rad_, v_rad_s_, tau_applied_Nm_;
  std::int64_t clamp_count_ = 0;
  std::int64_t nonfinite_count_ = 0;
  Eigen::Vector3d contact_force_world_N_ = Eigen::Vector3d::Zero();
  int contact_count_ = 0;
  /// Per MuJoCo body: whether an external force acts, the force (world) [N] and its point in the
  /// body frame [m].
  std::vector<std::uint8_t> external_on_;
  std::vector<Eigen::Vector3d> external_f_world_N_, external_p_body_m_;
  bool any_external_ = false;
  StepObserver observer_ = nullptr;
  void* observer_context_ = nullptr;
};

}  // namespace cosmik::sim
