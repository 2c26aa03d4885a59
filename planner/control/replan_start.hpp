#pragma once
// Which state a planning step starts from. Re-planning from the measured state resets the
// reference every period, so under joint friction the PD error never grows enough to move the
// arm the last centimetres (the plant sticks while every new plan asks for a tiny motion).
// Re-planning from the active plan's reference keeps the reference moving, while the measured
// state takes over whenever tracking is worse than a bound (a push, a collision, a restart).
#include <Eigen/Core>

#include "planner/control/plan.hpp"

namespace cosmik::control {

struct ReplanPolicy {
  enum class Mode { kMeasured, kReference };
  Mode mode = Mode::kReference;
  double max_position_error_rad = 0.05;    ///< per joint, beyond it the measured state is used. [rad]
  double max_velocity_error_rad_s = 0.5;   ///< per joint. [rad/s]
};

struct StartState {
  Eigen::VectorXd q_rad;
  Eigen::VectorXd v_rad_s;
  bool from_reference = false;  ///< false when the measured state was used
};

/// Start state given the plan being tracked, the planned-time instant being followed
/// `plan_clock_ns`, the pace `speed_scale` it is followed at (the torque loop's speed and
/// separation monitoring stretches its timing) and the measured (q, v). The measured velocity is compared with the
/// reference's at that pace; a start from the reference takes the plan's own velocity at that
/// instant, so the next plan goes on along the path at the planned speed and the torque loop keeps
/// slowing it, instead of planning the slowed motion as its own (which it would slow again).
StartState chooseStartState(const Plan& active, std::int64_t plan_clock_ns, double speed_scale,
                            const Eigen::VectorXd& q_rad, const Eigen::VectorXd& v_rad_s, const ReplanPolicy& policy);

}  // namespace cosmik::control
