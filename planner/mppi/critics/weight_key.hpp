#pragma once
// One YAML-settable weight: the key it has below `weights.`, the member of a weights struct it
// sets, and what it means. Cost terms and scorers list theirs as `static constexpr kKeys[]`; the
// planner's YAML table and its validation are built from those lists.
namespace cosmik::mppi::critics {

template <class Weights>
struct WeightKey {
  const char* key;          ///< below `weights.`, e.g. "goal_position"
  double Weights::*member;  ///< the weight it sets
  const char* doc;          ///< meaning and unit
};

}  // namespace cosmik::mppi::critics
