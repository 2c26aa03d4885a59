#include "planner/mppi/mppi_config_yaml.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <string>

namespace cosmik::mppi {
namespace {

using config::YamlMap;

/// Sets one field from `key` of the map it is given in.
using Setter = std::function<void(const YamlMap&, const char* key, MppiConfig&)>;

template <class T>
T read(const YamlMap& m, const char* key, T current) {
  if constexpr (std::is_same_v<T, int>) return m.integer(key, current);
  else return m.number(key, current);
}

template <class T>
Setter field(T MppiConfig::*member) {
  return [member](const YamlMap& m, const char* key, MppiConfig& c) { c.*member = read(m, key, c.*member); };
}
Setter weight(double CostWeights::*member) {
  return [member](const YamlMap& m, const char* key, MppiConfig& c) { c.weights.*member = m.number(key, c.weights.*member); };
}
Setter cat(double CatParameters::*member) {
  return [member](const YamlMap& m, const char* key, MppiConfig& c) { c.cat.*member = m.number(key, c.cat.*member); };
}

void setScoring(const YamlMap& m, const char* key, MppiConfig& c) {
  const std::string v = m.choice(key, "cosmik", {"cosmik", "cat", "vanilla"});
  c.scoring = v == "vanilla" ? Scoring::kVanilla : Scoring::kCat;
}
void setCatScale(const YamlMap& m, const char* key, MppiConfig& c) {
  const std::string v = m.choice(key, toString(c.cat.scale), {"ema", "ema_or_batch_max"});
  c.cat.scale = v == "ema" ? CatScale::kEma : CatScale::kEmaOrBatchMax;
}
void setCombination(const YamlMap& m, const char* key, MppiConfig& c) {
  const std::string v = m.choice(key, toString(c.cat.combination), {"product", "max"});
  c.cat.combination = v == "product" ? HazardCombination::kProduct : HazardCombination::kMax;
}
void setFinalStateOnce(const YamlMap& m, const char* key, MppiConfig& c) {
  c.final_state_once = m.boolean(key, c.final_state_once);
}
void setSeed(const YamlMap& m, const char* key, MppiConfig& c) { c.seed = m.unsigned64(key, c.seed); }
void setNoise(const YamlMap& m, const char* key, MppiConfig& c) { c.noise_std_rad_s2 = m.numbers(key, c.noise_std_rad_s2); }
void setSpeedCapReach(const YamlMap& m, const char* key, MppiConfig& c) {
  c.people_speed_cap.reach_m = m.number(key, c.people_speed_cap.reach_m);
}

/// `table` plus a `weights.<key>` setter for each key of the critics and the vanilla scorer.
std::map<std::string, Setter> withWeights(std::map<std::string, Setter> table) {
  for (const auto& k : kCostWeightKeys) table.emplace(std::string("weights.") + k.key, weight(k.member));
  return table;
}

/// Every setting by its full key; a dot names a nested map ("weights.collision").
const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = withWeights({
      {"samples", field(&MppiConfig::samples)},
      {"horizon", field(&MppiConfig::horizon)},
      {"dt_s", field(&MppiConfig::dt_s)},
      {"threads", field(&MppiConfig::threads)},
      {"temperature", field(&MppiConfig::temperature)},
      {"step_size", field(&MppiConfig::step_size)},
      {"discount", field(&MppiConfig::discount)},
      {"final_state_once", setFinalStateOnce},
      {"savgol_half_window", field(&MppiConfig::savgol_half_window)},
      {"savgol_order", field(&MppiConfig::savgol_order)},
      {"safety_margin_m", field(&MppiConfig::safety_margin_m)},
      {"noise_std_rad_s2", setNoise},
      {"noise_correlation", field(&MppiConfig::noise_correlation)},
      {"wide_noise_every", field(&MppiConfig::wide_noise_every)},
      {"wide_noise_scale", field(&MppiConfig::wide_noise_scale)},
      {"joint_limit_margin_rad", field(&MppiConfig::joint_limit_margin_rad)},
      {"velocity_limit_fraction", field(&MppiConfig::velocity_limit_fraction)},
      {"acceleration_limit_fraction", field(&MppiConfig::acceleration_limit_fraction)},
      {"speed_cap_reach_m", setSpeedCapReach},
      {"max_scene_capsules", field(&MppiConfig::max_scene_capsules)},
      {"max_scene_spheres", field(&MppiConfig::max_scene_spheres)},
      {"max_scene_boxes", field(&MppiConfig::max_scene_boxes)},
      {"scoring", setScoring},
      {"seed", setSeed},
      {"cat.p_max_collision", cat(&CatParameters::p_max_collision)},
      {"cat.p_max_limits", cat(&CatParameters::p_max_limits)},
      {"cat.tau_c", cat(&CatParameters::tau_c)},
      {"cat.tau_b", cat(&CatParameters::tau_b)},
      {"cat.epsilon", cat(&CatParameters::epsilon)},
      {"cat.c_max_floor", cat(&CatParameters::c_max_floor)},
      {"cat.c_max", setCatScale},
      {"cat.combination", setCombination},
  });
  return table;
}

/// The keys a map at `prefix` ("" or "weights.") may hold: settings and nested maps.
std::vector<std::string> keysUnder(const std::string& prefix) {
  std::vector<std::string> known;
  for (const auto& [full, setter] : setters()) {
    if (!full.starts_with(prefix)) continue;
    const std::string rest = full.substr(prefix.size());
    const std::string key = rest.substr(0, rest.find('.'));
    if (std::find(known.begin(), known.end(), key) == known.end()) known.push_back(key);
  }
  return known;
}

void applyMap(const YamlMap& m, const std::string& prefix, MppiConfig& config) {
  m.rejectUnknown(keysUnder(prefix));
  for (const std::string& key : m.keys()) {
    const auto it = setters().find(prefix + key);
    if (it != setters().end()) it->second(m, key.c_str(), config);
    else applyMap(m.map(key.c_str()), prefix + key + ".", config);
  }
}

}  // namespace

void applyConfigYaml(const YamlMap& settings, MppiConfig& config) { applyMap(settings, "", config); }

}  // namespace cosmik::mppi
