#pragma once
// A list of critics evaluated as one: their weights in one struct, their float parameters in one
// tuple, their costs added in list order (which fixes the order of the float additions).
#include <array>
#include <cstddef>
#include <tuple>

#include "planner/mppi/critics/critic.hpp"

namespace cosmik::mppi::critics {

/// The keys of the weight groups G in order, as keys of Target, a struct derived from all their
/// Weights (a base's member pointer converts to one of the derived struct).
template <class Target, WeightGroup... G>
consteval auto weightKeys() {
  std::array<WeightKey<Target>, (std::size(G::kKeys) + ... + 0)> keys{};
  std::size_t i = 0;
  (
      [&] {
        for (const auto& k : G::kKeys) keys[i++] = {k.key, k.member, k.doc};
      }(),
      ...);
  return keys;
}

template <Critic... C>
struct CriticSet {
  /// Every critic's weights, a base each: members keep their critic's names (their YAML keys).
  struct Weights : C::Weights... {};

  /// Every critic's lane-loop parameters.
  struct Params {
    std::tuple<typename C::Params...> terms;

    template <Critic K>
    [[nodiscard]] typename K::Params& of() { return std::get<typename K::Params>(terms); }
    template <Critic K>
    [[nodiscard]] const typename K::Params& of() const { return std::get<typename K::Params>(terms); }
  };

  [[nodiscard]] static Params params(const Weights& w) { return {{C::params(w)...}}; }

  /// cost[l] += the sum of the critics' stage costs.
  static void addStage(const Params& p, const StageLanes& s, float* cost) {
    (C::addStage(std::get<typename C::Params>(p.terms), s, cost), ...);
  }
  /// cost[l] += the sum of the critics' terminal costs.
  static void addTerminal(const Params& p, const StageLanes& s, float* cost) {
    (C::addTerminal(std::get<typename C::Params>(p.terms), s, cost), ...);
  }

  /// The critics' keys then those of the groups G, as keys of Target (see weightKeys).
  template <class Target, WeightGroup... G>
  static consteval auto keys() {
    return weightKeys<Target, C..., G...>();
  }
};

}  // namespace cosmik::mppi::critics
