#pragma once
// l_x = ||x - x_ref||^2_Qx with x_ref = (q_ref, 0): posture regularisation and speed damping.
#include "planner/mppi/lanes.hpp"

namespace cosmik::mppi::critics {

inline void addJointStateCost(int dof, const float (*q_rad)[kLanes], const float (*v_rad_s)[kLanes],
                              const float* q_ref_rad, float w_q, float w_v, float* cost) {
  for (int j = 0; j < dof; ++j)
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) {
      const float dq = q_rad[j][l] - q_ref_rad[j];
      cost[l] += w_q * dq * dq + w_v * v_rad_s[j][l] * v_rad_s[j][l];
    }
}

}  // namespace cosmik::mppi::critics
