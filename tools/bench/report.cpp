#include "tools/bench/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace cosmik::bench {
namespace {

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return std::nan("");
  const double pos = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

double mean(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

nlohmann::json finiteOrNull(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json toJson(const GbmpcTally& t) {
  return {{"solves", t.solves},
          {"converged", t.converged},
          {"iteration_limit", t.iteration_limit},
          {"time_limit", t.time_limit},
          {"infeasible", t.infeasible},
          {"failed", t.failed},
          {"iterations_mean", t.solves > 0 ? static_cast<double>(t.iterations) / t.solves : 0.0}};
}

/// The solves of all trials of a GB-MPC row.
GbmpcTally total(const RunRecord& run) {
  GbmpcTally sum;
  for (const EpisodeResult& t : run.trials) {
    const GbmpcTally& g = t.gbmpc;
    sum.solves += g.solves;
    sum.converged += g.converged;
    sum.iteration_limit += g.iteration_limit;
    sum.time_limit += g.time_limit;
    sum.infeasible += g.infeasible;
    sum.failed += g.failed;
    sum.iterations += g.iterations;
  }
  return sum;
}

}  // namespace

Aggregate aggregate(const RunRecord& run) {
  Aggregate a;
  std::vector<double> all_ms, dist, min_d, smooth, ep;
  int ok = 0;
  for (const auto& t : run.trials) {
    ok += t.success ? 1 : 0;
    a.collisions += (t.collided || t.self_collided) ? 1 : 0;
    all_ms.insert(all_ms.end(), t.plan_ms.begin(), t.plan_ms.end());
    dist.push_back(t.dist_to_target_cm);
    if (std::isfinite(t.min_dist_cm)) min_d.push_back(t.min_dist_cm);
    smooth.push_back(t.smoothness);
    ep.push_back(t.episode_s);
  }
  a.success_rate = run.trials.empty() ? 0.0 : static_cast<double>(ok) / static_cast<double>(run.trials.size());
  a.dist_cm = mean(dist);
  a.min_dist_mean_cm = mean(min_d);
  a.min_dist_worst_cm = min_d.empty() ? std::nan("") : *std::min_element(min_d.begin(), min_d.end());
  a.smoothness = mean(smooth);
  a.episode_s = mean(ep);
  a.plan_ms = percentiles(all_ms);
  return a;
}

Percentiles percentiles(std::vector<double> s) {
  Percentiles p;
  if (s.empty()) return p;
  std::sort(s.begin(), s.end());
  p.mean = mean(s);
  p.p50 = quantile(s, 0.5);
  p.p90 = quantile(s, 0.9);
  p.p99 = quantile(s, 0.99);
  p.max = s.back();
  return p;
}

nlohmann::json toJson(const mppi::MppiConfig& c) {
  const auto& w = c.weights;
  return {{"samples", c.samples},
          {"horizon", c.horizon},
          {"dt_s", c.dt_s},
          {"threads", c.threads},
          {"temperature", c.temperature},
          {"step_size", c.step_size},
          {"discount", c.discount},
          {"final_state_once", c.final_state_once},
          {"savgol_half_window", c.savgol_half_window},
          {"savgol_order", c.savgol_order},
          {"noise_std_rad_s2", c.noise_std_rad_s2},
          {"noise_correlation", c.noise_correlation},
          {"wide_noise_every", c.wide_noise_every},
          {"wide_noise_scale", c.wide_noise_scale},
          {"safety_margin_m", c.safety_margin_m},
          {"joint_limit_margin_rad", c.joint_limit_margin_rad},
          {"velocity_limit_fraction", c.velocity_limit_fraction},
          {"acceleration_limit_fraction", c.acceleration_limit_fraction},
          {"scoring", mppi::toString(c.scoring)},
          {"seed", c.seed},
          {"weights",
           {{"goal_position", w.goal_position},
            {"goal_rotation", w.goal_rotation},
            {"terminal_goal_position", w.terminal_goal_position},
            {"terminal_goal_rotation", w.terminal_goal_rotation},
            {"joint_position", w.joint_position},
            {"joint_velocity", w.joint_velocity},
            {"terminal_joint_velocity", w.terminal_joint_velocity},
            {"control", w.control},
            {"collision", w.collision},
            {"joint_limit", w.joint_limit}}},
          {"cat",
           {{"p_max_collision", c.cat.p_max_collision},
            {"p_max_limits", c.cat.p_max_limits},
            {"tau_c", c.cat.tau_c},
            {"tau_b", c.cat.tau_b},
            {"epsilon", c.cat.epsilon},
            {"c_max_floor", c.cat.c_max_floor},
            {"c_max", mppi::toString(c.cat.scale)},
            {"combination", mppi::toString(c.cat.combination)}}}};
}

nlohmann::json toJson(const RunRecord& run) {
  nlohmann::json trials = nlohmann::json::array();
  for (std::size_t i = 0; i < run.trials.size(); ++i) {
    const EpisodeResult& t = run.trials[i];
    const Percentiles p = percentiles(t.plan_ms);
    trials.push_back({{"seed", run.seeds[i]},
                      {"success", t.success},
                      {"goals_reached", t.goals_reached},
                      {"goals_total", t.goals_total},
                      {"dist_to_target_cm", t.dist_to_target_cm},
                      {"orientation_error_rad", t.orientation_error_rad},
                      {"min_dist_cm", finiteOrNull(t.min_dist_cm)},
                      {"min_self_dist_cm", finiteOrNull(t.min_self_dist_cm)},
                      {"collided", t.collided || t.self_collided},
                      {"self_collided", t.self_collided},
                      {"smoothness", t.smoothness},
                      {"plan_ms_mean", p.mean},
                      {"plan_ms_p50", p.p50},
                      {"plan_ms_p99", p.p99},
                      {"episode_s", t.episode_s},
                      {"wall_s", t.wall_s},
                      {"torque_clamps", t.torque_clamps},
                      {"fault", t.fault},
                      {"contact_brakes", t.contact_brakes},
                      {"speed_scaled_cycles", t.speed_scaled_cycles},
                      {"loop_stops", t.loop_stops}});
    if (run.gbmpc) trials.back()["gbmpc_solves"] = toJson(t.gbmpc);
  }
  const Aggregate a = aggregate(run);
  nlohmann::json j = {{"scenario", run.scenario},
                      {"method", run.method},
                      {"expect_infeasible", run.expect_infeasible},
                      {"config", toJson(run.config)},
                      {"straight_line",
                       {{"joint_space_clearance_cm", finiteOrNull(run.straight_line.joint_space_m * 100.0)},
                        {"cartesian_clearance_cm", finiteOrNull(run.straight_line.cartesian_m * 100.0)},
                        {"cartesian_complete", run.straight_line.cartesian_complete},
                        {"start_clearance_cm", finiteOrNull(run.straight_line.start_m * 100.0)},
                        {"start_held_clearance_cm", finiteOrNull(run.straight_line.start_held_m * 100.0)},
                        {"goals_clearance_cm", finiteOrNull(run.straight_line.goals_m * 100.0)},
                        {"goals_to_last_rest_cm", finiteOrNull(run.straight_line.goals_to_last_rest_m * 100.0)}}},
                      {"trials", trials},
                      {"aggregate",
                       {{"trials", run.trials.size()},
                        {"success", a.success_rate},
                        {"dist_to_target_cm", a.dist_cm},
                        {"min_dist_cm", finiteOrNull(a.min_dist_mean_cm)},
                        {"min_dist_worst_cm", finiteOrNull(a.min_dist_worst_cm)},
                        {"collided", a.collisions},
                        {"smoothness", a.smoothness},
                        {"plan_ms_mean", a.plan_ms.mean},
                        {"plan_ms_p50", a.plan_ms.p50},
                        {"plan_ms_p99", a.plan_ms.p99},
                        {"episode_s", a.episode_s}}}};
  if (run.gbmpc) {
    const gbmpc::GbmpcOptions& g = *run.gbmpc;
    j["gbmpc"] = {{"max_iterations", g.max_iterations},
                  {"max_solve_time_s", g.max_solve_time_s},
                  {"tolerance", g.tolerance},
                  {"constraint_tolerance", g.constraint_tolerance},
                  {"control_rate_weight", g.control_rate_weight},
                  {"compensate_latency", g.compensate_latency},
                  {"solves", toJson(total(run))}};
    j["aggregate"]["plan_ms_p90"] = a.plan_ms.p90;
    j["aggregate"]["plan_ms_max"] = a.plan_ms.max;
  }
  return j;
}

std::string formatTable(const std::vector<RunRecord>& runs) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %-8s %7s %9s %12s %12s %7s %11s %8s %8s\n", "scenario", "method",
                "success", "collided", "dist_tgt_cm", "min_dist_cm", "worst", "smoothness", "plan_p50", "plan_p99");
  os << line;
  for (const auto& r : runs) {
    const Aggregate a = aggregate(r);
    std::snprintf(line, sizeof line, "%-22s %-8s %7.2f %5d/%-3zu %12.2f %12.2f %7.2f %11.1f %8.2f %8.2f\n",
                  r.scenario.c_str(), r.method.c_str(), a.success_rate, a.collisions, r.trials.size(), a.dist_cm,
                  a.min_dist_mean_cm, a.min_dist_worst_cm, a.smoothness, a.plan_ms.p50, a.plan_ms.p99);
    os << line;
  }
  for (const auto& r : runs) {
    if (!r.gbmpc) continue;
    const GbmpcTally t = total(r);
    const Aggregate a = aggregate(r);
    const double n = std::max(1, t.solves);
    std::snprintf(line, sizeof line,
                  "gbmpc %s: %d solves, %.0f %% converged, %.0f %% iteration limit, %.0f %% time limit, %.0f %% "
                  "infeasible or failed, %.1f iterations per solve; plan p90 %.1f ms, max %.1f ms\n",
                  r.scenario.c_str(), t.solves, 100.0 * t.converged / n, 100.0 * t.iteration_limit / n,
                  100.0 * t.time_limit / n, 100.0 * (t.infeasible + t.failed) / n,
                  static_cast<double>(t.iterations) / n, a.plan_ms.p90, a.plan_ms.max);
    os << line;
  }
  os << "success: every goal within tolerance (2.5 cm, 0.1 rad) at the end, no collision; min_dist: mean over\n"
        "trials of the smallest clearance (worst: over all trials); smoothness: sum |dtau|^2 over 1 kHz commands\n"
        "[N^2 m^2]; plan_p50/p99: planner wall time per step over all steps of all trials [ms]\n";
  return os.str();
}

}  // namespace cosmik::bench
