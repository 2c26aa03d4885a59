#include "planner/mppi/mppi_config.hpp"

#include <cmath>
#include <sstream>

namespace cosmik::mppi {
namespace {

template <class T>
std::string reason(const char* field, const char* what, T got) {
  std::ostringstream os;
  os << field << ": " << what << ", got " << got;
  return os.str();
}

bool finitePositive(double x) { return std::isfinite(x) && x > 0.0; }
bool finiteNonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

std::string MppiConfig::validate(int dof) const {
  if (samples < 2 || samples > 100000) return reason("samples", "must be in [2, 100000]", samples);
  if (horizon < 1 || horizon > 256) return reason("horizon", "must be in [1, 256]", horizon);
  if (!finitePositive(dt_s) || dt_s > 1.0) return reason("dt_s", "must be in (0, 1]", dt_s);
  if (threads < 1 || threads > 256) return reason("threads", "must be in [1, 256]", threads);
  if (!finitePositive(temperature)) return reason("temperature", "must be > 0", temperature);
  if (!(step_size > 0.0 && step_size <= 1.0)) return reason("step_size", "must be in (0, 1]", step_size);
  if (!(discount > 0.0 && discount <= 1.0)) return reason("discount", "must be in (0, 1]", discount);
  if (savgol_half_window < 0 || savgol_half_window > 16)
    return reason("savgol_half_window", "must be in [0, 16]", savgol_half_window);
  if (savgol_half_window > 0 && (savgol_order < 0 || savgol_order >= 2 * savgol_half_window + 1))
    return reason("savgol_order", "must be in [0, 2 savgol_half_window]", savgol_order);
  if (static_cast<int>(noise_std_rad_s2.size()) != dof)
    return reason("noise_std_rad_s2", "needs one entry per joint", noise_std_rad_s2.size());
  for (double s : noise_std_rad_s2)
    if (!finiteNonNegative(s)) return reason("noise_std_rad_s2", "entries must be >= 0", s);
  if (!(noise_correlation >= 0.0 && noise_correlation < 1.0))
    return reason("noise_correlation", "must be in [0, 1)", noise_correlation);
  if (wide_noise_every < 0 || wide_noise_every > 1000)
    return reason("wide_noise_every", "must be in [0, 1000]", wide_noise_every);
  if (!(std::isfinite(wide_noise_scale) && wide_noise_scale >= 1.0))
    return reason("wide_noise_scale", "must be >= 1", wide_noise_scale);
  if (!finiteNonNegative(safety_margin_m)) return reason("safety_margin_m", "must be >= 0", safety_margin_m);
  if (!finiteNonNegative(joint_limit_margin_rad))
    return reason("joint_limit_margin_rad", "must be >= 0", joint_limit_margin_rad);
  if (!(velocity_limit_fraction > 0.0 && velocity_limit_fraction <= 1.0))
    return reason("velocity_limit_fraction", "must be in (0, 1]", velocity_limit_fraction);
  if (!(acceleration_limit_fraction > 0.0 && acceleration_limit_fraction <= 1.0))
    return reason("acceleration_limit_fraction", "must be in (0, 1]", acceleration_limit_fraction);
  const PeopleSpeedCap& cap = people_speed_cap;
  if (!finiteNonNegative(cap.distance_m))
    return reason("people_speed_cap.distance_m", "must be >= 0", cap.distance_m);
  if (cap.enabled() && !finitePositive(cap.speed_m_s))
    return reason("people_speed_cap.speed_m_s", "must be > 0", cap.speed_m_s);
  if (cap.enabled() && !finitePositive(cap.deceleration_m_s2))
    return reason("people_speed_cap.deceleration_m_s2", "must be > 0", cap.deceleration_m_s2);
  if (!finiteNonNegative(cap.reach_m)) return reason("speed_cap_reach_m", "must be >= 0", cap.reach_m);
  if (person_draws.draws < 0 || person_draws.draws > 64)
    return reason("person_draws.draws", "must be in [0, 64]", person_draws.draws);
  if (!finitePositive(person_draws.clip_sigmas))
    return reason("person_draws.clip_sigmas", "must be > 0", person_draws.clip_sigmas);
  for (const auto& k : kCostWeightKeys)
    if (!finiteNonNegative(weights.*k.member))
      return reason((std::string("weights.") + k.key).c_str(), "must be >= 0", weights.*k.member);
  if (!(cat.p_max_collision > 0.0 && cat.p_max_collision <= 1.0))
    return reason("cat.p_max_collision", "must be in (0, 1]", cat.p_max_collision);
  if (!(cat.p_max_limits > 0.0 && cat.p_max_limits <= 1.0))
    return reason("cat.p_max_limits", "must be in (0, 1]", cat.p_max_limits);
  if (!(cat.tau_c >= 0.0 && cat.tau_c < 1.0)) return reason("cat.tau_c", "must be in [0, 1)", cat.tau_c);
  if (!(cat.tau_b >= 0.0 && cat.tau_b < 1.0)) return reason("cat.tau_b", "must be in [0, 1)", cat.tau_b);
  if (!finitePositive(cat.epsilon)) return reason("cat.epsilon", "must be > 0", cat.epsilon);
  if (!finitePositive(cat.c_max_floor)) return reason("cat.c_max_floor", "must be > 0", cat.c_max_floor);
  if (max_scene_capsules < 0 || max_scene_spheres < 0 || max_scene_boxes < 0)
    return reason("max_scene_*", "capacities must be >= 0", -1);
  return {};
}

const char* toString(Scoring s) { return s == Scoring::kCat ? "cosmik" : "vanilla"; }
const char* toString(CatScale s) { return s == CatScale::kEma ? "ema" : "ema_or_batch_max"; }
const char* toString(HazardCombination c) { return c == HazardCombination::kProduct ? "product" : "max"; }

}  // namespace cosmik::mppi
