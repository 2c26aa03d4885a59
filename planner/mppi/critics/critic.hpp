#pragma once
// The interface of a cost term ("critic") of the rollouts. A critic is a type with
//   Weights   its weights in double, with defaults (members named as their YAML keys),
//   kKeys     a constexpr list of WeightKey<Weights>, one per member,
//   Params    what its lane loops read: the weights in float and the targets they score against,
//   params(w)            Params from Weights,
//   addStage(p, s, c)    c[l] += the stage cost of lane l,
//   addTerminal(p, s, c) c[l] += the terminal cost of lane l (of the final state).
// Everything is static and inline, resolved at compile time: no indirect call in the lane loops.
#include <concepts>
#include <iterator>

#include "planner/mppi/critics/weight_key.hpp"
#include "planner/mppi/lanes.hpp"

namespace cosmik::mppi::critics {

/// The state of kLanes rollouts at one stage, as the critics read it.
struct StageLanes {
  int dof = 0;
  const float (*q_rad)[kLanes] = nullptr;     ///< [joint][lane] [rad]
  const float (*v_rad_s)[kLanes] = nullptr;   ///< [joint][lane] [rad/s]
  const float (*a_rad_s2)[kLanes] = nullptr;  ///< applied accelerations [joint][lane] [rad/s^2]
  const PoseLanes* X_world_tcp = nullptr;
};

/// Types whose weights are YAML settings (critics, and the vanilla scorer's penalties).
template <class G>
concept WeightGroup = requires {
  typename G::Weights;
  { G::kKeys[0] } -> std::convertible_to<WeightKey<typename G::Weights>>;
  std::size(G::kKeys);
};

template <class C>
concept Critic = WeightGroup<C> && requires(const typename C::Weights& w, const typename C::Params& p,
                                            const StageLanes& s, float* cost) {
  { C::params(w) } -> std::same_as<typename C::Params>;
  C::addStage(p, s, cost);
  C::addTerminal(p, s, cost);
};

}  // namespace cosmik::mppi::critics
