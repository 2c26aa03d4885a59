#pragma once
// The rollouts' task cost (shared/DESIGN.md §2): l_task = l_ee + l_x + l_u per stage and
// l_T = l_ee + l_x on the final state, each term with its own weights. A cost term is added by
// writing its critic and listing it here: CostWeights, the YAML keys, the rollout's float copy
// and the rollout kernels follow the list, in its order.
#include "planner/mppi/critics/control_cost.hpp"
#include "planner/mppi/critics/critic_set.hpp"
#include "planner/mppi/critics/goal_pose_cost.hpp"
#include "planner/mppi/critics/joint_state_cost.hpp"

namespace cosmik::mppi::critics {

using TaskCritics = CriticSet<GoalPoseCost, JointStateCost, ControlCost>;

}  // namespace cosmik::mppi::critics
