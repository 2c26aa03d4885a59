#pragma once
// The low-level law of the paper (eq. 21), run by the torque loop at 1 kHz:
//   tau = RNEA(q*, v*, a*) + Kp (q* - q) + Kd (v* - v),
// where (q*, v*, a*) is the plan integrated from its start state to the current instant
// (ReferenceTiming::kContinuous), or, as eq. 21 writes it, the end of the plan's first stage x1*
// with the first stage's acceleration, held until the next plan (kHoldFirstStage). The follower
// gives the reference and its feed-forward; the torque loop closes the PD, on the host or, with
// MIT-mode motors, on the motor (daemon/torque_loop/torque_loop.hpp).
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "planner/control/plan.hpp"
#include "planner/model/dynamics.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/model/robot_model.hpp"

namespace cosmik::control {

struct FollowerGains {
  std::array<double, kPlanMaxDof> kp_Nm_rad{};   ///< position gain per joint. [N m/rad]
  std::array<double, kPlanMaxDof> kd_Nms_rad{};  ///< velocity gain per joint. [N m s/rad]
};

/// The robot's own gains (its YAML's `follower_gains`), in FollowerGains' fixed-size form.
FollowerGains followerGains(const model::RobotDescription& robot);

/// Which instant of a plan the reference is.
enum class ReferenceTiming : std::uint8_t {
  kContinuous,      ///< the plan at the current instant
  kHoldFirstStage,  ///< x1* = the plan at t_start + dt, and a0*, from the plan's start on
};

struct PlanReference {
  Eigen::VectorXd q_ref_rad;    ///< q* at this instant. [rad]
  Eigen::VectorXd v_ref_rad_s;  ///< v*. [rad/s]
  Eigen::VectorXd a_ref_rad_s2; ///< a*. [rad/s^2]
  Eigen::VectorXd tau_ff_Nm;    ///< RNEA(q*, v*, a*). [N m]
  bool past_end = false;        ///< the plan has run out (the caller should treat it as stale)
};

class PlanFollower {
 public:
  explicit PlanFollower(const model::RobotModel& model);

  /// The reference of `plan` at `t_ns` and its feed-forward. Allocation-free.
  const PlanReference& reference(const Plan& plan, std::int64_t t_ns,
                                 ReferenceTiming timing = ReferenceTiming::kContinuous);

 private:
  const model::RobotModel& model_;
  model::RneaWorkspace ws_;
  PlanBoundaries boundaries_;  ///< of the plan last followed, rebuilt when the plan changes
  PlanReference out_;
};

}  // namespace cosmik::control
