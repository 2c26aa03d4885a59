#pragma once
// l_u = ||a||^2_Qu. With acceleration control the paper's u - u_grav is the acceleration itself.
#include "planner/mppi/lanes.hpp"

namespace cosmik::mppi::critics {

inline void addControlCost(int dof, const float (*a_rad_s2)[kLanes], float w_u, float* cost) {
  for (int j = 0; j < dof; ++j)
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) cost[l] += w_u * a_rad_s2[j][l] * a_rad_s2[j][l];
}

}  // namespace cosmik::mppi::critics
