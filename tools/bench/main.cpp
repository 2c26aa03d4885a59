// cosmik-bench: the Table-I simulation benchmark (cosmikd's torque and planner loops in closed loop
// against the MuJoCo plant), a planner-only timing mode and a planner-only scaling sweep. See README.md "Benchmark".
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "daemon/config/daemon_config.hpp"
#include "planner/control/plan_follower.hpp"
#include "planner/model/data_dir.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config_yaml.hpp"
#include "planner/mppi/mppi_planner.hpp"
#include "tools/bench/episode.hpp"
#include "tools/bench/planner_timing.hpp"
#include "tools/bench/report.hpp"
#include "tools/bench/scenario.hpp"
#include "tools/bench/straight_line.hpp"
#include "tools/bench/sweep.hpp"
#include "tools/bench/paper_report.hpp"
#include "tools/bench/trajectory_html.hpp"
#include "tools/viz/web_root.hpp"

namespace fs = std::filesystem;
using namespace cosmik;

extern char** environ;

namespace {

/// Ordered by collision pair count (on the Panda with the work cell's 5 capsules: 72, 83, 83 with
/// a box, 116, 204).
const std::vector<std::string> kSweepScenarios{"s1_free", "s2_capsule", "s6_box_blocks_path", "s4_pocket",
                                               "s5_capsule_ring"};

struct Options {
  std::vector<std::string> scenarios;  ///< empty: s1_free, or kSweepScenarios for a sweep
  std::string method = "cosmik";
  int trials = 1;
  std::uint64_t seed = 1;
  std::string json_out;
  std::string trajectory_dir;
  bool html = false;  ///< with trajectory_dir: a self-contained HTML replay per trial
  std::string report_dir;  ///< Table I in the paper's layout and its figures (tools/bench/paper_report.hpp)
  std::string robot;                  ///< empty: the config's robot
  std::string daemon_config;          ///< empty: the robot's shipped sim config, or daemon/cosmikd_sim.yaml
  std::string workspace_map;          ///< empty: the robot's shipped map (workspace_map.hpp), or none
  bench::WorkspaceMap workspace;
  bool planner_only = false;
  int samples = -1, horizon = -1, threads = -1;
  int steps = -1;   ///< -1: 300 planner-only, grid.steps per configuration in a sweep
  int warmup = -1;  ///< -1: 10 planner-only, grid.warmup in a sweep
  bool sweep = false;
  std::string sweep_out;
  bench::SweepGrid grid;
  bool quiet = false;
  double latency_ms = -1.0;           ///< fixed plan latency instead of the measured one
  bench::EstimatorModel estimator;    ///< how the estimator shows the moving capsules
  std::string prediction = "on";      ///< on | off: moving capsules planned along their fitted motion (human.prediction)
  double estimator_latency_ms = 30.0;
  std::vector<std::string> settings;  ///< KEY=VALUE planner overrides applied last
};

/// The daemon's planner settings with the scenario's overrides, the method, the seed and the
/// command line's settings on top.
mppi::MppiConfig configFor(const bench::Scenario& s, const Options& o, const mppi::MppiConfig& daemon_planner,
                           mppi::Scoring scoring, std::uint64_t seed) {
  mppi::MppiConfig c = daemon_planner;
  mppi::applyConfigYaml(o.workspace.planner_overrides, c);
  mppi::applyConfigYaml(s.planner_overrides, c);
  c.scoring = scoring;
  c.seed = seed;
  for (const std::string& kv : o.settings) mppi::applyConfigYaml(config::YamlMap::parseOverride(kv, "--set"), c);
  if (o.samples > 0) c.samples = o.samples;
  if (o.horizon > 0) c.horizon = o.horizon;
  if (o.threads > 0) c.threads = o.threads;
  return c;
}

/// The MPPI scorings of --method (planner-only timing and the sweep time MPPI alone).
std::vector<mppi::Scoring> methods(const std::string& m) {
  if (m == "cosmik") return {mppi::Scoring::kCat};
  if (m == "vanilla") return {mppi::Scoring::kVanilla};
  if (m == "both") return {mppi::Scoring::kCat, mppi::Scoring::kVanilla};
  if (m == "gbmpc" || m == "all")
    throw std::invalid_argument("--method " + m + ": GB-MPC runs in the closed loop only (not --planner-only or --sweep)");
  throw std::invalid_argument("--method: must be cosmik, vanilla, both, gbmpc or all, got '" + m + "'");
}

/// A method of the closed loop: MPPI with a scoring, or GB-MPC on the same planner settings.
struct Method {
  mppi::Scoring scoring = mppi::Scoring::kCat;
  bool gbmpc = false;
  [[nodiscard]] std::string name() const { return gbmpc ? "gbmpc" : mppi::toString(scoring); }
};

std::vector<Method> closedLoopMethods(const std::string& m) {
  if (m == "gbmpc") return {{mppi::Scoring::kCat, true}};
  if (m == "all") return {{mppi::Scoring::kCat}, {mppi::Scoring::kVanilla}, {mppi::Scoring::kCat, true}};
  std::vector<Method> out;
  for (const mppi::Scoring s : methods(m)) out.push_back({s});
  return out;
}

void writeSceneJson(const bench::Scenario& s, const model::RobotDescription& robot, double episode_s,
                    double dt_s, const fs::path& out) {
  auto vec = [](const Eigen::Vector3d& v) { return std::vector<double>{v.x(), v.y(), v.z()}; };
  nlohmann::json j;
  j["scenario"] = s.name;
  nlohmann::json robot_caps = nlohmann::json::array();
  for (const auto& c : robot.capsules)
    robot_caps.push_back({{"name", c.name},
                          {"link", robot.model.bodies[static_cast<std::size_t>(c.body)].name},
                          {"p0_m", vec(c.capsule_body.p0)},
                          {"p1_m", vec(c.capsule_body.p1)},
                          {"radius_m", c.capsule_body.radius}});
  j["robot_capsules_in_link_frame"] = robot_caps;
  j["self_pairs"] = robot.self_pairs;
  nlohmann::json frames = nlohmann::json::array();
  for (double t = 0.0; t <= episode_s + 1e-9; t += s.hasMovingObstacles() ? dt_s : episode_s + 1.0) {
    const mppi::Scene sc = s.sceneAt(t);
    nlohmann::json f;
    f["t_s"] = t;
    for (const auto& c : sc.capsules)
      f["capsules"].push_back({{"p0_m", vec(c.p0)}, {"p1_m", vec(c.p1)}, {"radius_m", c.radius}});
    for (const auto& sp : sc.spheres) f["spheres"].push_back({{"center_m", vec(sp.center)}, {"radius_m", sp.radius}});
    for (const auto& b : sc.boxes) {
      const Eigen::Quaterniond q(b.X_frame_box.linear());
      f["boxes"].push_back({{"center_m", vec(b.X_frame_box.translation())},
                            {"orientation_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                            {"half_extents_m", vec(b.half_extents)}});
    }
    frames.push_back(f);
  }
  j["obstacles_over_time"] = frames;
  j["note"] = "Obstacles are in the world (robot base) frame; robot capsules are in the named URDF link frames.";
  std::ofstream(out) << j.dump(1) << '\n';
}

/// Times planning steps on the scenario's scene at t = 0; with more than one thread also a
/// single-thread planner in the same loop, for the speed-up.
int runPlannerOnly(const Options& o, const daemon::DaemonConfig& daemon) {
  const model::RobotDescription& robot = daemon.robot;
  const bench::Scenario s = bench::loadScenario(o.scenarios.front(), robot, o.workspace);
  const int steps = o.steps > 0 ? o.steps : 300;
  const int warmup = o.warmup >= 0 ? o.warmup : 10;
  nlohmann::json all = nlohmann::json::array();
  for (const mppi::Scoring scoring : methods(o.method)) {
    const mppi::MppiConfig cfg = configFor(s, o, daemon.planner, scoring, o.seed);
    std::vector<int> thread_counts{cfg.threads};
    if (cfg.threads > 1) thread_counts.push_back(1);
    const bench::PlannerTiming timing = bench::timePlannerSteps(s, robot, cfg, thread_counts, steps, warmup);
    const int self_pairs = static_cast<int>(robot.self_pairs.size());
    std::printf("planner-only %s: scenario %s, K=%d (%d blocks of %d), T=%d, pairs=%d (%d robot-scene + %d self), %d steps, "
                "%.1f %% of pair evaluations exact (the rest culled by the broad phase)\n",
                mppi::toString(scoring), s.name.c_str(), cfg.samples, timing.blocks, mppi::kLanes, cfg.horizon,
                timing.pairs, timing.pairs - self_pairs, self_pairs, steps, 100.0 * timing.exact_pair_fraction);
    nlohmann::json per_threads = nlohmann::json::array();
    const std::vector<bench::Percentiles>& pct = timing.step_ms;
    for (std::size_t p = 0; p < pct.size(); ++p) {
      const bench::Percentiles& q = pct[p];
      std::printf("  threads %d: mean %.2f ms, p50 %.2f ms, p90 %.2f ms, p99 %.2f ms, max %.2f ms\n", thread_counts[p],
                  q.mean, q.p50, q.p90, q.p99, q.max);
      per_threads.push_back({{"threads", thread_counts[p]},
                             {"plan_ms_mean", q.mean},
                             {"plan_ms_p50", q.p50},
                             {"plan_ms_p90", q.p90},
                             {"plan_ms_p99", q.p99},
                             {"plan_ms_max", q.max}});
    }
    nlohmann::json rec = {{"scenario", s.name},
                          {"method", mppi::toString(scoring)},
                          {"pairs", timing.pairs},
                          {"exact_pair_fraction", timing.exact_pair_fraction},
                          {"steps", steps},
                          {"plan_ms_mean", pct.front().mean},
                          {"plan_ms_p50", pct.front().p50},
                          {"plan_ms_p90", pct.front().p90},
                          {"plan_ms_p99", pct.front().p99},
                          {"plan_ms_max", pct.front().max},
                          {"by_threads", per_threads},
                          {"config", bench::toJson(cfg)}};
    if (pct.size() > 1) {
      const double speedup = pct[1].p50 / pct[0].p50;
      std::printf("  speed-up of %d threads over 1 at p50: %.2fx\n", cfg.threads, speedup);
      rec["speedup_p50"] = speedup;
    }
    all.push_back(rec);
  }
  if (!o.json_out.empty()) std::ofstream(o.json_out) << all.dump(2) << '\n';
  return 0;
}

/// Runs the plotting script tools/SCRIPT IN OUT; returns its exit status (127: no interpreter).
int runPlotScript(const char* script_name, const fs::path& in, const fs::path& out) {
  // Debian's interpreter first: python3-matplotlib lives there, not in a user's virtualenv.
  const std::string python = ::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3";
  const std::string script = model::dataPath(std::string("tools/") + script_name);
  std::vector<std::string> args{python, script, in.string(), out.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  pid_t pid = -1;
  if (::posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  if (::waitpid(pid, &status, 0) != pid) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int runSweep(const Options& o, const daemon::DaemonConfig& daemon) {
  const model::RobotDescription& robot = daemon.robot;
  const std::vector<mppi::Scoring> scorings = methods(o.method);
  if (scorings.size() != 1) throw std::invalid_argument("--sweep: one --method at a time (cosmik or vanilla)");
  bench::SweepGrid grid = o.grid;
  grid.workspace = o.workspace;
  grid.scenarios = o.scenarios.empty() ? kSweepScenarios : o.scenarios;
  if (grid.scenarios.size() == 1 && grid.scenarios.front() == "all") grid.scenarios = bench::shippedScenarioNames();
  grid.steps = o.steps > 0 ? o.steps : grid.steps;
  grid.warmup = o.warmup >= 0 ? o.warmup : grid.warmup;
  if (!o.sweep_out.empty()) fs::create_directories(o.sweep_out);
  const bench::SweepResult r = bench::runSweep(
      grid, robot, [&](const bench::Scenario& s) { return configFor(s, o, daemon.planner, scorings.front(), o.seed); },
      o.quiet ? nullptr : stderr);
  const std::string table = bench::formatSweepTable(r);
  std::printf("%s", table.c_str());
  const std::string json = bench::toJson(r).dump(2) + '\n';
  if (!o.json_out.empty()) std::ofstream(o.json_out) << json;
  if (o.sweep_out.empty()) return 0;
  const fs::path dir(o.sweep_out);
  std::ofstream(dir / "sweep.json") << json;
  std::ofstream(dir / "sweep.txt") << table;
  if (const int rc = runPlotScript("plot_sweep.py", dir / "sweep.json", dir / "sweep.png"); rc != 0) {
    std::fprintf(stderr,
                 "cosmik-bench: plotting failed (exit %d; is python3-matplotlib installed?); the results are in %s, "
                 "plot them with tools/plot_sweep.py %s %s\n",
                 rc, (dir / "sweep.json").c_str(), (dir / "sweep.json").c_str(), (dir / "sweep.png").c_str());
    return 3;
  }
  std::printf("sweep: %s, %s, %s\n", (dir / "sweep.json").c_str(), (dir / "sweep.txt").c_str(),
              (dir / "sweep.png").c_str());
  return 0;
}

/// The trial's trajectory CSV as a self-contained replay beside it (tools/bench/trajectory_html.hpp).
void writeHtml(const bench::Scenario& s, const bench::EpisodeOptions& eo, const std::string& method, std::uint64_t seed,
               const bench::EpisodeResult& r) {
  bench::TrajectoryHtml html;
  html.csv_path = eo.trajectory_csv;
  html.html_path = fs::path(eo.trajectory_csv).replace_extension(".html").string();
  char title[256];
  std::snprintf(title, sizeof title, "%s %s seed %llu: %s, min clearance %.1f cm, final distance %.1f cm", s.name.c_str(),
                method.c_str(), static_cast<unsigned long long>(seed),
                r.success ? "success" : (r.collided || r.self_collided ? "COLLIDED" : "missed"), r.min_dist_cm,
                r.dist_to_target_cm);
  html.title = title;
  html.web_root = viz::defaultWebRoot();
  bench::writeTrajectoryHtml(s, eo.daemon, html);
  std::fprintf(stderr, "  replay: %s\n", html.html_path.c_str());
}

/// --report DIR: the table in the paper's layout (markdown, LaTeX), every run's JSON record, and
/// the figures (tools/plot_report.py). Returns the exit code: 3 when plotting failed.
int writeReport(const std::vector<bench::RunRecord>& runs, const nlohmann::json& records, const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "table1.md") << bench::paperTableMarkdown(runs);
  std::ofstream(dir / "table1.tex") << bench::paperTableLatex(runs);
  std::ofstream(dir / "runs.json") << records.dump(2) << '\n';
  std::ofstream(dir / "figures.json") << bench::reportFigureData(runs).dump() << '\n';
  if (const int rc = runPlotScript("plot_report.py", dir / "figures.json", dir); rc != 0) {
    std::fprintf(stderr,
                 "cosmik-bench: plotting failed (exit %d; is python3-matplotlib installed?); the tables are in %s, "
                 "plot them with tools/plot_report.py %s %s\n",
                 rc, dir.c_str(), (dir / "figures.json").c_str(), dir.c_str());
    return 3;
  }
  std::printf("report: %s (table1.md, table1.tex, runs.json, distance_*.png, planning_time_cdf.png)\n", dir.c_str());
  return 0;
}

int runClosedLoop(const Options& o, const daemon::DaemonConfig& daemon) {
  const model::RobotDescription& robot = daemon.robot;
  std::vector<std::string> names = o.scenarios;
  if (names.size() == 1 && names.front() == "all") names = bench::shippedScenarioNames();
  std::vector<bench::RunRecord> runs;
  nlohmann::json all = nlohmann::json::array();
  // The report's figures are drawn from the trials' trajectories.
  const std::string trajectory_dir =
      o.trajectory_dir.empty() && !o.report_dir.empty() ? (fs::path(o.report_dir) / "trajectories").string() : o.trajectory_dir;
  if (!trajectory_dir.empty()) fs::create_directories(trajectory_dir);
  for (const auto& name : names) {
    const bench::Scenario s = bench::loadScenario(name, robot, o.workspace);
    const bench::StraightLineClearance sl = bench::straightLineClearance(s, robot);
    if (!o.quiet) {
      std::fprintf(stderr,
                   "[%s] %s\n  straight-line clearance: joint space %.1f cm, Cartesian %.1f cm; at the start %.1f cm "
                   "(%s), held there %.1f cm (%s), at the goals %.1f cm (%s)",
                   s.name.c_str(), s.description.c_str(), sl.joint_space_m * 100, sl.cartesian_m * 100, sl.start_m * 100,
                   sl.start_capsule.c_str(), sl.start_held_m * 100, sl.start_held_capsule.c_str(), sl.goals_m * 100,
                   sl.goals_capsule.c_str());
      if (std::isfinite(sl.goals_to_last_rest_m))
        std::fprintf(stderr, ", to the person's last rest %.1f cm (%s)", sl.goals_to_last_rest_m * 100,
                     sl.goals_to_last_rest_capsule.c_str());
      std::fputc('\n', stderr);
    }
    for (const Method& method : closedLoopMethods(o.method)) {
      bench::RunRecord run;
      run.scenario = s.name;
      run.method = method.name();
      run.expect_infeasible = s.expect_infeasible;
      run.straight_line = sl;
      for (int k = 0; k < o.trials; ++k) {
        const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(k);
        bench::EpisodeOptions eo;
        eo.daemon = daemon;
        eo.plant = daemon.plant;
        eo.daemon.planner = configFor(s, o, daemon.planner, method.scoring, seed);
        if (method.gbmpc) eo.gbmpc = run.gbmpc = gbmpc::GbmpcOptions{};
        if (o.prediction == "off") eo.daemon.human.prediction.lookahead_s = 0.0;
        run.config = eo.daemon.planner;
        if (o.latency_ms >= 0.0) eo.fixed_latency_s = o.latency_ms * 1e-3;
        eo.estimator = o.estimator;
        eo.estimator.latency_s = o.estimator_latency_ms * 1e-3;
        if (!trajectory_dir.empty()) {
          const std::string stem = s.name + "_" + run.method + "_seed" + std::to_string(seed);
          eo.trajectory_csv = (fs::path(trajectory_dir) / (stem + ".csv")).string();
          writeSceneJson(s, robot, s.episode_s, eo.daemon.planner.dt_s, fs::path(trajectory_dir) / (stem + "_scene.json"));
          run.trajectory_csvs.push_back(eo.trajectory_csv);
        }
        const bench::EpisodeResult r = bench::runEpisode(s, eo);
        if (o.html) writeHtml(s, eo, run.method, seed, r);
        if (!o.quiet)
          std::fprintf(stderr, "  %-7s seed %-3llu %s  dist %.2f cm  rot %.3f rad  min clearance %.2f cm  %.2f s sim  plan p50 %.2f ms%s%s\n",
                       run.method.c_str(), static_cast<unsigned long long>(seed),
                       r.success ? "success" : (r.collided || r.self_collided ? "COLLIDED" : (r.fault.empty() ? "missed " : "FAULT  ")),
                       r.dist_to_target_cm, r.orientation_error_rad, r.min_dist_cm, r.episode_s, bench::percentiles(r.plan_ms).p50,
                       r.fault.empty() ? "" : "  fault: ", r.fault.c_str());
        run.seeds.push_back(seed);
        run.trials.push_back(r);
      }
      all.push_back(bench::toJson(run));
      runs.push_back(std::move(run));
    }
  }
  std::printf("%s", bench::formatTable(runs).c_str());
  if (!o.json_out.empty()) {
    std::ofstream(o.json_out) << (all.size() == 1 ? all.front() : all).dump(2) << '\n';
  }
  return o.report_dir.empty() ? 0 : writeReport(runs, all, o.report_dir);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cosmik-bench: COSMIK-MPPI / vanilla MPPI simulation benchmark (paper Table I)"};
  Options o;
  std::string sweep_scenarios;
  for (const auto& n : kSweepScenarios) sweep_scenarios += " " + n;
  app.add_option("--scenario", o.scenarios,
                 "Shipped scenario name, a scenario YAML path, or 'all' (repeatable; default s1_free, with --sweep" +
                     sweep_scenarios + ")");
  app.add_option("--method", o.method, "cosmik | vanilla | both | gbmpc | all (all: cosmik, vanilla, gbmpc)")->capture_default_str();
  app.add_option("--trials", o.trials, "Trials per scenario and method (seeds seed..seed+N-1)")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--seed", o.seed, "First seed")->capture_default_str();
  app.add_option("--json", o.json_out, "Write the results as JSON to this file");
  auto* trajectory =
      app.add_option("--trajectory", o.trajectory_dir, "Write per-trial CSV (plant rate) and resolved scene JSON here");
  app.add_flag("--html", o.html, "With --trajectory: per trial also NAME_METHOD_seedS.html, a self-contained 3D replay")
      ->needs(trajectory);
  app.add_option("--config", o.daemon_config,
                 "cosmikd config whose control path runs (robot, torque loop, gains, planner, human and goal "
                 "policies; default: the robot's daemon/cosmikd_ROBOT_sim.yaml if shipped, else daemon/cosmikd_sim.yaml)");
  app.add_option("--robot", o.robot,
                 "Robot to run instead of the config's: a shipped robot's name (planner/robots/NAME/NAME.yaml) or a "
                 "robot YAML; its gains replace the config's");
  app.add_option("--workspace", o.workspace_map,
                 "Workspace map of the scenarios for this robot (default: tools/scenarios/workspaces/ROBOT.yaml when "
                 "shipped, else the scenarios as written)");
  auto* planner_only =
      app.add_flag("--planner-only", o.planner_only, "Time planning steps on the scenario's fixed scene, no plant");
  auto* samples = app.add_option("--samples", o.samples, "Override K (rollouts)")->check(CLI::Range(2, 100000));
  auto* horizon = app.add_option("--horizon", o.horizon, "Override T (stages)")->check(CLI::Range(1, 128));
  auto* threads = app.add_option("--threads", o.threads, "Override rollout threads")->check(CLI::Range(1, 256));
  app.add_option("--steps", o.steps, "Planner-only and sweep: timed steps (per configuration; default 300, " +
                                         std::to_string(o.grid.steps) + " with --sweep)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--warmup", o.warmup, "Planner-only and sweep: discarded steps before the timed ones (default 10, " +
                                           std::to_string(o.grid.warmup) + " with --sweep)")
      ->check(CLI::Range(0, 1000000));
  auto* sweep = app.add_flag("--sweep", o.sweep,
                             "Planner-only scaling sweep over the scenarios x --sweep-samples x --sweep-horizons x "
                             "--sweep-threads: progress, a table with the speed-up over 1 thread, --json/--sweep-out")
                    ->excludes(planner_only, samples, horizon, threads);
  app.add_option("--report", o.report_dir,
                 "Closed loop: write Table I in the paper's layout beside the paper's numbers (table1.md, "
                 "table1.tex), runs.json and the figures (distance to the obstacles over time per scenario, the CDF "
                 "of planning time; tools/plot_report.py) into this directory; trajectories go to DIR/trajectories "
                 "unless --trajectory says where")
      ->excludes(planner_only, sweep);
  app.add_option("--sweep-samples", o.grid.samples, "Sweep: K values, comma-separated")
      ->delimiter(',')->check(CLI::Range(2, 100000))->needs(sweep)->capture_default_str();
  app.add_option("--sweep-horizons", o.grid.horizons, "Sweep: T values, comma-separated")
      ->delimiter(',')->check(CLI::Range(1, 128))->needs(sweep)->capture_default_str();
  app.add_option("--sweep-threads", o.grid.threads, "Sweep: thread counts, comma-separated (1 is always timed)")
      ->delimiter(',')->check(CLI::Range(1, 256))->needs(sweep)->capture_default_str();
  app.add_option("--sweep-out", o.sweep_out, "Sweep: write sweep.json, sweep.txt (the table) and sweep.png "
                                             "(tools/plot_sweep.py) into this directory")
      ->needs(sweep);
  app.add_option("--latency-ms", o.latency_ms,
                 "Apply each plan this long after its start instead of after its measured compute time")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--prediction", o.prediction,
                 "on | off: moving capsules planned along the motion fitted to what the estimator showed, "
                 "or frozen where last seen")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  app.add_option("--estimator-hz", o.estimator.rate_hz, "Frames per second the simulated estimator captures")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  app.add_option("--estimator-latency-ms", o.estimator_latency_ms, "Capture to arrival of each frame (ms)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--set", o.settings, "Planner setting KEY=VALUE, e.g. weights.goal_position=200 (repeatable)");
  app.add_flag("--quiet", o.quiet, "No per-trial progress on stderr");
  CLI11_PARSE(app, argc, argv);
  try {
    const std::string robot_yaml = o.robot.empty() ? std::string() : model::robotYaml(o.robot);
    std::string config = o.daemon_config;
    if (config.empty() && !robot_yaml.empty()) {
      const std::string own = model::dataPath("daemon/cosmikd_" + fs::path(robot_yaml).stem().string() + "_sim.yaml");
      if (fs::is_regular_file(own)) config = own;
    }
    daemon::DaemonConfig daemon = daemon::loadDaemonConfig(config.empty() ? model::dataPath("daemon/cosmikd_sim.yaml") : config);
    if (!robot_yaml.empty() && fs::canonical(robot_yaml) != fs::canonical(daemon.robot_yaml)) {
      daemon.robot = model::loadRobotDescription(robot_yaml);
      daemon.robot_yaml = robot_yaml;
      daemon.gains = control::followerGains(daemon.robot);
    }
    if (!o.workspace_map.empty()) {
      o.workspace = bench::loadWorkspaceMap(o.workspace_map);
    } else if (const auto shipped = bench::shippedWorkspaceMap(daemon.robot_yaml)) {
      o.workspace = bench::loadWorkspaceMap(*shipped);
    }
    if (o.sweep) return runSweep(o, daemon);
    if (o.scenarios.empty()) o.scenarios = {"s1_free"};
    if (o.planner_only) return runPlannerOnly(o, daemon);
    return runClosedLoop(o, daemon);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-bench: %s\n", e.what());
    return 2;
  }
}
