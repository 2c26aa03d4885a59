#pragma once
// Contact detection in the torque loop: a generalized momentum observer (De Luca et al. 2003;
// Haddadin, De Luca, Albu-Schaeffer 2017) on the measured joint positions, velocities and torques,
// with the model's rigid-body dynamics. Its residual r estimates the external joint torque; a
// contact is a residual above a per-joint threshold that clears what the model's error gives in
// free motion.
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "drivers/arm/arm_io.hpp"
#include "planner/model/dynamics.hpp"
#include "planner/model/robot_model.hpp"

namespace cosmik::daemon {

/// What the torque loop does once the detector reports a contact.
enum class ContactReaction : std::uint8_t {
  /// Stop and hold: the loop holds the measured position where the contact was seen (the PD
  /// holds against the push) and refuses plans until an operator clears the contact. For a
  /// pinch or a collision with a fixture: the arm does not press further and does not move off.
  kStopAndHold,
  /// Yield: gravity compensation plus joint damping only, no position reference: the arm gives
  /// way to the push and comes to rest where it is let go. For a person who bumps into it or
  /// pushes it aside. Plans are refused until an operator clears the contact, as above.
  kYield,
};

/// Defaults: the Panda at 1 kHz, against the MuJoCo plant's model error (drivers/sim,
/// PlantConfig defaults: armature 0.05 kg m^2, viscous 0.3 / 0.1 N m s/rad, friction loss
/// 0.3 / 0.15 N m, none of which the rigid model has).
struct ContactDetectorConfig {
  /// Whether a contact is reported (and reacted to). The estimate is computed either way.
  bool enabled = true;
  /// Observer gain K_O: the residual follows the external torque as a first-order lag of time
  /// constant 1 / K_O (20 ms at 50 /s). Higher: faster detection, but velocity noise enters the
  /// residual directly as K_O M(q) dv (M up to ~2 kg m^2 on the Panda's shoulder: 0.01 rad/s of
  /// velocity quantization is 1 N m at 50 /s). Unit: [1/s]
  double observer_gain_per_s = 50.0;
  /// Contact when |r_j| exceeds this on joint j. Unit: [N m]
  ///
  /// 1.5x the largest free-motion |r_j| measured on the default MuJoCo plant, rounded up to
  /// 0.1 N m (tests/daemon/torque_loop/contact_detector_test.cpp,
  /// FreeMotionResidualStaysBelowTheDefaultThresholds): the Panda around q_ready under the torque
  /// loop's law (RNEA feed-forward + PD, Panda gains) following plans of 20 ms stages at half its
  /// joint speed limits: cosines on every joint, and random piecewise-constant accelerations up to
  /// half and up to all of its acceleration limits (the planner's own bound). Largest |r| [N m],
  /// joints 1-7:
  ///   up to 0.5 a_max (cosines, random plans): 0.86 0.69 0.77 0.82 0.59 0.67 0.64
  ///   up to 1.0 a_max (cosines, random plans): 1.18 0.90 0.96 1.04 0.88 1.10 1.07
  /// The thresholds take the second row. The residual is what the rigid model leaves out: rotor
  /// inertia x acceleration (0.05 kg m^2 x up to 20 rad/s^2), viscous damping x speed and the
  /// friction loss, filtered by the observer; on a real arm, measure it again (and add the
  /// velocity quantization's K_O M dv). Entry 8: for an 8-joint arm, to be measured likewise.
  std::array<double, arm::kMaxJoints> threshold_Nm{1.8, 1.4, 1.5, 1.6, 1.4, 1.7, 1.7, 1.7};
  /// Consecutive cycles a joint's estimate stays beyond its threshold on the same side before a
  /// contact is reported: a noise spike, or a late reply that flips the estimate's sign from one
  /// cycle to the next, does not stop the arm. At 1 kHz, 3 ms.
  int min_cycles_above = 3;
  /// The observer starts this long after the loop begins to drive the arm (its first hold after
  /// start, a re-enable): until the brakes have let go and the hold has taken the arm's weight,
  /// the torque the motors report is not what holds the arm. [ns]
  std::int64_t settle_ns = 100'000'000;
  ContactReaction reaction = ContactReaction::kStopAndHold;
};

/// One update's outcome.
struct ContactVerdict {
  /// The joint whose |estimate| / threshold is the largest and above 1 (for min_cycles_above
  /// cycles in a row); -1: no contact, or detection disabled.
  int joint = -1;
  /// That joint's estimated external torque (signed). Unit: [N m]
  double torque_Nm = 0.0;
  [[nodiscard]] bool contact() const noexcept { return joint >= 0; }
};

/// The generalized momentum observer, one instance per arm, owned by the torque thread.
///
/// With p = M(q) v and the rigid model M(q) vdot + C(q, v) v + g(q) = tau + tau_ext,
/// pdot = tau + C^T(q, v) v - g(q) + tau_ext (since Mdot = C + C^T), so
///   r(t) = K_O (p(t) - p(0) - int_0^t (tau + C^T v - g + r) ds)
/// obeys rdot = K_O (tau_ext - r): a first-order filter of the external torque that needs no
/// acceleration. RNEA gives n(q, v) = C v + g (no acceleration), and C^T v - g = Mdot v - n.
///
/// Discretisation, per cycle k of length dt (tau_k: the torque that acted over the cycle):
///   p_hat_k = p_hat_{k-1} + (tau_k - (n_k + n_{k-1}) / 2) dt + (M_k - M_{k-1}) (v_k + v_{k-1}) / 2 + r_k dt
///   r_k     = K_O (p_k - p_hat_k)   solved for r_k (backward Euler in r: stable at any K_O dt)
/// i.e. r_k = (K_O / (1 + K_O dt)) (p_k - p_hat_{k-1} - (tau_k - n_bar) dt - dM v_bar).
/// so that r_k - tau_ext = rho (r_{k-1} - tau_ext), rho = 1 / (1 + K_O dt), for a constant
/// external torque. tau is held over the cycle (what a motor applies), so its integral is exact;
/// the integral of Mdot v is taken as the change of M times the mean velocity and that of n by
/// the trapezoid rule: both second order, they leave a residual of order dt^2 / 12 times the
/// second time derivative of (n - Mdot v), ~1e-4 N m in the Panda's motions at half speed, far
/// below the model error. (Against MuJoCo the floor is 0.01-0.02 N m while moving: its own step
/// is first order, tests/daemon/torque_loop/contact_detector_test.cpp.)
///
/// Real-time use: the constructor sizes every buffer; reset() and update() do not allocate, lock,
/// log or throw.
class ContactDetector {
 public:
  /// Throws std::invalid_argument when the model has more than arm::kMaxJoints joints or the
  /// config is out of range (gain not finite and > 0, a threshold of the first dof joints not
  /// finite and > 0, min_cycles_above < 1). Keeps a reference to `model`, which must outlive it.
  ContactDetector(const model::RobotModel& model, const ContactDetectorConfig& config);

  /// Starts observing at (`q_rad`, `v_rad_s`) [rad, rad/s] (dof entries): the estimate is 0 and
  /// p(0) = M(q) v. Call before the first update and whenever feedback was interrupted. Vectors
  /// of another size are ignored.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& q_rad, const Eigen::Ref<const Eigen::VectorXd>& v_rad_s) noexcept;

  /// One cycle: `q_rad`, `v_rad_s` measured now, `tau_applied_Nm` the joint torque that acted over
  /// the `dt_s` since the previous call (the motors' measured torque) [rad, rad/s, N m, s]. A
  /// non-finite entry, a vector of another size or dt_s <= 0 leaves the observer as it was and
  /// returns no contact.
  [[nodiscard]] ContactVerdict update(const Eigen::Ref<const Eigen::VectorXd>& q_rad,
                                      const Eigen::Ref<const Eigen::VectorXd>& v_rad_s,
                                      const Eigen::Ref<const Eigen::VectorXd>& tau_applied_Nm, double dt_s) noexcept;

  /// The residual r: estimated external joint torque per joint, dof entries. Unit: [N m]
  [[nodiscard]] const Eigen::VectorXd& externalTorque() const noexcept { return r_Nm_; }
  [[nodiscard]] const ContactDetectorConfig& config() const noexcept { return config_; }
  [[nodiscard]] int dof() const noexcept { return static_cast<int>(r_Nm_.size()); }

 private:
  /// M_, n_ and p_ at q_, v_.
  void evaluateModel() noexcept;
  /// The joint with the largest |r| / threshold above 1, after the debounce.
  ContactVerdict judge() noexcept;

  const model::RobotModel& model_;
  ContactDetectorConfig config_;
  model::RneaWorkspace rnea_ws_;
  model::CrbaWorkspace crba_ws_;
  // This cycle's measurement and model terms; *_prev_ the previous cycle's.
  Eigen::VectorXd q_, v_, tau_;
  Eigen::MatrixXd M_, M_prev_, dM_;   ///< M(q) [kg m^2] and its change over the cycle
  Eigen::VectorXd n_, n_prev_;        ///< n(q, v) = C(q, v) v + g(q) [N m]
  Eigen::VectorXd v_prev_, v_bar_;
  Eigen::VectorXd p_;                 ///< M(q) v [N m s]
  Eigen::VectorXd p_hat_;             ///< observer's momentum: p(0) + int (tau - n + Mdot v + r) [N m s]
  Eigen::VectorXd dMv_;               ///< int Mdot v over the cycle [N m s]
  Eigen::VectorXd zero_;              ///< a zero acceleration for RNEA
  Eigen::VectorXd r_Nm_;              ///< the residual [N m]
  std::array<int, arm::kMaxJoints> run_above_{};  ///< per joint: cycles in a row above (+) or below (-) its threshold
};

}  // namespace cosmik::daemon
