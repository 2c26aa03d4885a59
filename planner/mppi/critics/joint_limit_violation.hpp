#pragma once
// Joint-limit constraint violation of one stage: how far positions are outside the (shrunk)
// position limits plus how far speeds exceed the velocity limits. Zero inside. [rad] + [rad/s]*dt
#include "planner/mppi/lanes.hpp"

namespace cosmik::mppi::critics {

struct JointLimitsF {
  float q_min_rad[8];
  float q_max_rad[8];
  float v_max_rad_s[8];
  float v_weight_s = 0.02f;  ///< converts a speed excess into the same unit as a position excess
};

inline void addJointLimitViolation(int dof, const float (*q_rad)[kLanes], const float (*v_rad_s)[kLanes],
                                   const JointLimitsF& lim, float* violation) {
  for (int j = 0; j < dof; ++j)
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) {
      const float q = q_rad[j][l];
      const float v = v_rad_s[j][l];
      const float av = v < 0.f ? -v : v;
      const float over = q > lim.q_max_rad[j] ? q - lim.q_max_rad[j] : 0.f;
      const float under = q < lim.q_min_rad[j] ? lim.q_min_rad[j] - q : 0.f;
      const float fast = av > lim.v_max_rad_s[j] ? av - lim.v_max_rad_s[j] : 0.f;
      violation[l] += over + under + lim.v_weight_s * fast;
    }
}

}  // namespace cosmik::mppi::critics
