#pragma once
// Parameters of the MPPI planner (shared/DESIGN.md §2). Defaults are the values the Table-I
// benchmark was tuned with on the Panda; every field says its unit.
#include <cstdint>
#include <string>
#include <vector>

#include "planner/mppi/critics/task_critics.hpp"
#include "planner/mppi/people_speed_cap.hpp"
#include "planner/mppi/scoring/vanilla_scorer.hpp"

namespace cosmik::mppi {

/// How a rollout's constraint violations enter its score.
enum class Scoring {
  kVanilla,  ///< STORM: additive penalty w_c * v_c (and w_lim * v_lim) on the stage cost
  kCat,      ///< COSMIK-MPPI: violations are termination hazards on a shifted reward
};

/// The `weights.*` settings: every task critic's (critics/task_critics.hpp), then the vanilla
/// scorer's constraint penalties. One base per group, so each weight is named as its key.
struct CostWeights : critics::TaskCritics::Weights, VanillaScorer::Weights {};

/// Every `weights.*` key in order (the YAML table and validation are built from it).
inline constexpr auto kCostWeightKeys = critics::TaskCritics::keys<CostWeights, VanillaScorer>();

/// What normalises a stage's violation into its hazard.
enum class CatScale {
  kEma,             ///< c_max alone (the paper's eq. 17): a batch worse than the EMA saturates at p_max
  kEmaOrBatchMax,   ///< max(c_max, batch max): the worst rollout of every batch is at exactly p_max
};

/// How the collision and joint-limit hazards of one stage combine.
enum class HazardCombination {
  kProduct,  ///< 1 - (1 - d_c)(1 - d_l): independent terminations
  kMax,      ///< max(d_c, d_l)
};

struct CatParameters {
  double p_max_collision = 0.5;   ///< p^c_max: hazard at full-scale collision violation. [-]
  double p_max_limits = 0.5;      ///< hazard at full-scale joint-limit violation. [-]
  double tau_c = 0.95;            ///< EMA factor of c_max. [-]
  double tau_b = 0.95;            ///< EMA factor of the reward baselines b, b_T. [-]
  double epsilon = 1e-6;          ///< keeps baselines strictly above the worst cost. [cost]
  double c_max_floor = 1e-4;      ///< c_max never drops below this. [m] (collision), [rad] (limits)
  CatScale scale = CatScale::kEma;
  HazardCombination combination = HazardCombination::kProduct;
};

/// People's poses drawn from their estimator's uncertainty (Scene::person_std_m,
/// person_draws.hpp): each of `draws` copies of the scene has every person capsule's endpoints
/// shifted by their own Gaussian draw, and block b of the rollouts is checked against copy
/// b mod draws. The mean plan's prediction and everything else see the scene as given.
struct PersonDraws {
  int draws = 0;             ///< copies of the scene; 0: off, the scene as given everywhere
  double clip_sigmas = 2.0;  ///< an endpoint's shift is at most this many std-devs long. [-]
};

struct MppiConfig {
  int samples = 1000;            ///< K, rollouts per step (rounded up to whole lane blocks)
  int horizon = 50;              ///< T, stages
  double dt_s = 0.02;            ///< stage duration (and planning period). [s]
  int threads = 2;               ///< rollout threads including the calling one
  double temperature = 0.7;      ///< beta. [cost]
  double step_size = 0.5;        ///< alpha_mu in (0, 1]. [-]
  double discount = 0.98;        ///< gamma in (0, 1]. [-]
  /// A rollout's last stage ends in x_T, which the terminal cost scores as well: when set, that
  /// stage's task cost is left out (its constraint violations still count), so x_T counts once.
  bool final_state_once = false;
  /// Savitzky-Golay smoothing of the mean acceleration across stages after each update
  /// (control_filter.hpp): window 2 m + 1 stages, the executed stages before it on the left. A
  /// smoothed mean that comes closer than the margin, and than the unsmoothed one, gives way to it.
  int savgol_half_window = 6;    ///< m; 0 = off
  int savgol_order = 2;          ///< degree of the local polynomial, < 2 m + 1
  /// Sampling standard deviation of the acceleration per joint. [rad/s^2]
  std::vector<double> noise_std_rad_s2{0.8, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8};
  /// Correlation of consecutive stages' sampling noise (AR(1) coefficient, 0 = white). [-]
  double noise_correlation = 0.6;
  /// Every n-th block of 16 rollouts samples with wide_noise_scale times the noise (0: off).
  int wide_noise_every = 4;
  double wide_noise_scale = 2.0;  ///< [-]
  double safety_margin_m = 0.05;  ///< d_th: violation starts this far from contact. [m]
  /// Planned joint positions must stay this far inside the URDF limits. [rad]
  double joint_limit_margin_rad = 0.05;
  /// Planned speeds must stay below this fraction of the URDF velocity limits. [-]
  double velocity_limit_fraction = 0.9;
  /// Sampled accelerations are clipped to this fraction of the robot's limits. [-]
  double acceleration_limit_fraction = 1.0;
  /// The torque loop's collaborative speed limit near people, a constraint like the joint limits
  /// (cosmikd copies it from safety.speed_separation; off by default). Key: speed_cap_reach_m.
  PeopleSpeedCap people_speed_cap;
  /// Off by default; cosmikd sets it from human.uncertainty.
  PersonDraws person_draws;
  Scoring scoring = Scoring::kCat;
  CostWeights weights;
  CatParameters cat;
  std::uint64_t seed = 1;
  int max_scene_capsules = 64;    ///< capacity reserved at configure time
  int max_scene_spheres = 32;
  int max_scene_boxes = 16;

  /// Empty when valid, else "field: reason" for the first offending field.
  [[nodiscard]] std::string validate(int dof) const;
  /// The acceleration limit of a joint whose robot limit is `a_max_rad_s2`, as the rollouts clip
  /// to it (a brake integrated like them must use the same). [rad/s^2]
  [[nodiscard]] double accelerationLimit(double a_max_rad_s2) const { return a_max_rad_s2 * acceleration_limit_fraction; }
};

[[nodiscard]] const char* toString(Scoring s);
[[nodiscard]] const char* toString(CatScale s);
[[nodiscard]] const char* toString(HazardCombination c);

}  // namespace cosmik::mppi
