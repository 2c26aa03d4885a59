#pragma once
// A check of each plan before it goes out: does it carry the arm into contact with the
// obstacles within the next moments, moving ones both where they will be by then and where they
// were seen? MPPI's constraints are soft (CaT hazards on sampled rollouts): when every sample
// near a person violates them, the weighted mean can still head into the person. The guard
// measures the mean's path with the exact (double) geometry of ClearanceProbe, independent of the
// planner's float kernels; the planner loop then publishes control::brakePlan instead. Only when
// the brake touches too does it send whichever of the two touches less deeply, and says so. The
// prediction is a constant-velocity fit; a plan is never judged on it alone.
#include <limits>

#include "planner/control/plan.hpp"
#include "planner/mppi/clearance_probe.hpp"

namespace cosmik::mppi {

struct ContactGuardConfig {
  /// How far ahead along a plan contact is looked for: about the time to stop plus one planning
  /// step. 0: no check. [s]
  double window_s = 0.2;
  /// A plan that starts in contact (a person came closer than the inflated capsules allow) may
  /// move out of it or stay; it counts when it goes this much deeper within the window, or any
  /// deeper within its first executed_s. [m]
  double min_deepening_m = 0.005;
  /// What the arm follows of a plan before the next one replaces it: a plan in contact that
  /// sinks further here, however little, counts. Without it each plan could promise to leave
  /// later while the arm sinks a little every step. [s]
  double executed_s = 0.04;
};

struct ContactVerdict {
  /// least_clearance_m < min(start_clearance_m, 0) - min_deepening_m, or from contact any
  /// deeper within executed_s.
  bool into_contact = false;
  double start_clearance_m = std::numeric_limits<double>::infinity();  ///< at the plan's q0. [m]
  double least_clearance_m = std::numeric_limits<double>::infinity();  ///< over the window's stage ends. [m]
  double least_at_s = 0.0;    ///< time into the plan of least_clearance_m. [s]
};

class ContactGuard {
 public:
  ContactGuard(const model::RobotDescription& robot, ContactGuardConfig config)
      : probe_(robot), config_(config), q_rad_(robot.model.dof()) {}

  [[nodiscard]] bool enabled() const { return config_.window_s > 0.0; }
  /// The robot's clearance to `scene` at the plan's start and at each stage end within window_s,
  /// each the smaller of: the moving capsules where they will be at that time, and where they are
  /// in `scene` (as seen).
  ContactVerdict check(const control::Plan& plan, const Scene& scene);

 private:
  /// `scene` (copied into moved_ by check) with its moving capsules placed t_s after the
  /// plan's start.
  const Scene& sceneAt(const Scene& scene, double t_s);

  ClearanceProbe probe_;
  ContactGuardConfig config_;
  Scene moved_;                         ///< sceneAt's copy; its vectors keep their capacity
  control::PlanBoundaries boundaries_;  ///< the checked plan's states at its stage ends
  Eigen::VectorXd q_rad_;               ///< one of them, for the probe
};

}  // namespace cosmik::mppi
