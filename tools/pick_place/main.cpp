// cosmik-pick-place: runs the pick-and-place sequence against a running cosmikd and reports
// (the main job of tools/demo). Exit 0: every goal reached without a collision; 1: a goal failed;
// 2: a collision (true clearance < 0).
#include <signal.h>

#include <charconv>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "tools/pick_place/pick_place_run.hpp"

namespace {
std::atomic<bool> g_stop{false};
extern "C" void onSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  using namespace cosmik;
  CLI::App app{"Pick-and-place sequence against a running cosmikd, with progress and a summary"};
  pick_place::RunOptions options;
  std::string json_path;
  std::string robot_yaml;
  bool contact_at_rest_allowed = false;
  std::vector<std::vector<double>> goal_xyz;
  std::vector<std::string> signal_on_goal;
  app.add_option("--lcm-url", options.lcm_url, "LCM URL")->capture_default_str();
  app.add_option("--key-file", options.key_file, "operator key that signs the goals")->capture_default_str();
  app.add_option("--truth-channel", options.truth_channel, "noise-free human capsules (cosmik-human)")->capture_default_str();
  app.add_option("--goal-timeout-s", options.goal_timeout_s, "per goal")->capture_default_str();
  app.add_option("--timeline", options.timeline_csv, "CSV of clearance and TCP speed over time");
  app.add_option("--json", json_path, "summary as JSON");
  std::string cell_path;
  app.add_option("--robot", robot_yaml, "robot YAML (default: planner/robots/panda/panda.yaml)");
  app.add_option("--cell", cell_path, "the goals (default: tools/pick_place/cells/<robot>.yaml)");
  app.add_option("--goal", goal_xyz, "X Y Z: a TCP position [m] (world, TCP pointing down); repeatable, in order "
                 "(default: the cell's goals)")->expected(3)->allow_extra_args(false);
  app.add_option("--dwell-s", options.dwell_s, "wait this long at each goal reached before sending the next [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--signal-on-goal", signal_on_goal,
                 "N:PID, send SIGUSR1 to process PID when goal N (1-based) is first sent (to begin the "
                 "injected faults and pushes of cosmik-simarm --faults-on-sigusr1 with it); repeatable");
  app.add_option("--resume-after-contact-s", options.resume_after_contact_s,
                 "S: play the operator who clears a contact cosmikd latched (RESUME) S seconds after it is reported, "
                 "and again while it stays (needs operator.accept_enable_resume)");
  app.add_flag("--allow-contact-at-rest", contact_at_rest_allowed,
               "a person who touches the arm at rest is reported, not failed (contact while it moves always fails)");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (robot_yaml.empty()) robot_yaml = model::defaultRobotYaml();
    const model::RobotDescription robot = model::loadRobotDescription(robot_yaml);
    std::vector<pick_place::PickPlaceGoal> goals =
        pick_place::loadCell(cell_path.empty() ? pick_place::cellPathFor(robot_yaml) : cell_path).goals;
    if (!goal_xyz.empty()) goals.clear();
    for (const std::vector<double>& p : goal_xyz) {
      pick_place::PickPlaceGoal g;
      g.p_world_tcp_m = {p[0], p[1], p[2]};
      if (!g.p_world_tcp_m.allFinite()) throw std::invalid_argument("--goal: X Y Z must be finite numbers [m]");
      goals.push_back(g);
    }
    std::vector<std::pair<std::size_t, pid_t>> signals;
    for (const std::string& text : signal_on_goal) {
      const auto bad = [&] {
        return std::invalid_argument("--signal-on-goal " + text + ": expected N:PID (a goal number from 1 to " +
                                     std::to_string(goals.size()) + ", a process id > 0)");
      };
      const auto colon = text.find(':');
      if (colon == std::string::npos) throw bad();
      const std::string n_text = text.substr(0, colon), pid_text = text.substr(colon + 1);
      long n = 0, pid = 0;
      const auto [n_end, n_ec] = std::from_chars(n_text.data(), n_text.data() + n_text.size(), n);
      const auto [pid_end, pid_ec] = std::from_chars(pid_text.data(), pid_text.data() + pid_text.size(), pid);
      if (n_ec != std::errc() || n_end != n_text.data() + n_text.size() || pid_ec != std::errc() ||
          pid_end != pid_text.data() + pid_text.size() || n < 1 || static_cast<std::size_t>(n) > goals.size() || pid <= 0)
        throw bad();
      signals.emplace_back(static_cast<std::size_t>(n - 1), static_cast<pid_t>(pid));
    }
    options.on_goal_sent = [&signals](std::size_t i) {
      for (const auto& [goal, pid] : signals)
        if (goal == i && ::kill(pid, SIGUSR1) != 0) std::fprintf(stderr, "cosmik-pick-place: cannot signal process %d\n", pid);
    };
    pick_place::PickPlaceRun run(robot, options);
    const pick_place::RunSummary s = run.run(goals, g_stop);
    const bool human_seen = std::isfinite(s.min_clearance_cm);
    std::printf("summary: goals reached %d/%d, min clearance %s, planning time p50 %.1f ms p99 %.1f ms, missed cycles %lld, "
                "missed CAN replies %lld, %s in %.1f s%s%s\n",
                s.goals_reached, s.goals_total, human_seen ? (std::to_string(s.min_clearance_cm).substr(0, 5) + " cm").c_str() : "- (no human seen)",
                s.plan_ms_p50, s.plan_ms_p99, static_cast<long long>(s.missed_cycles), static_cast<long long>(s.can_missed_replies),
                s.collided ? "COLLISION" : "no collision", s.duration_s, s.failure.empty() ? "" : "; ", s.failure.c_str());
    std::printf("safety: TCP at most %.3f m/s within %.2f m of the person (%.3f m/s while the arm was); separation down to "
                "%.1f cm (S_p then %.1f cm), speed scale down to %.2f, %lld contacts\n",
                s.max_tcp_speed_near_person_m_s, pick_place::kNearPerson_m, s.max_tcp_speed_arm_near_person_m_s, std::isfinite(s.min_separation_m) ? s.min_separation_m * 100.0 : -1.0,
                s.protective_separation_at_min_m * 100.0, s.min_speed_scale, static_cast<long long>(s.contacts));
    if (!json_path.empty()) {
      nlohmann::json j = {{"goals_reached", s.goals_reached},
                          {"goals_total", s.goals_total},
                          {"min_clearance_cm", human_seen ? nlohmann::json(s.min_clearance_cm) : nlohmann::json(nullptr)},
                          {"plan_ms_p50", s.plan_ms_p50},
                          {"plan_ms_p99", s.plan_ms_p99},
                          {"missed_cycles", s.missed_cycles},
                          {"missed_can_replies", s.can_missed_replies},
                          {"collided", s.collided},
                          {"min_clearance_moving_cm", std::isfinite(s.min_clearance_moving_cm) ? nlohmann::json(s.min_clearance_moving_cm) : nlohmann::json(nullptr)},
                          {"collided_while_moving", s.collided_while_moving},
                          {"duration_s", s.duration_s},
                          {"robot_state_samples", s.state_samples},
                          {"human_frames", s.human_frames},
                          {"near_person_m", pick_place::kNearPerson_m},
                          {"max_tcp_speed_near_person_m_s", s.max_tcp_speed_near_person_m_s},
                          {"max_tcp_speed_arm_near_person_m_s", s.max_tcp_speed_arm_near_person_m_s},
                          {"min_separation_m", std::isfinite(s.min_separation_m) ? nlohmann::json(s.min_separation_m) : nlohmann::json(nullptr)},
                          {"protective_separation_at_min_m", s.protective_separation_at_min_m},
                          {"min_speed_scale", s.min_speed_scale},
                          {"contacts", s.contacts},
                          {"goal_times_s", s.goal_times_s},
                          {"resumes_sent", s.resumes_sent},
                          {"faults", s.faults},
                          {"black_box_path", s.black_box_path},
                          {"failure", s.failure}};
      std::ofstream(json_path) << j.dump(2) << "\n";
    }
    if (s.collided_while_moving || (s.collided && !contact_at_rest_allowed)) return 2;
    return s.failure.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-pick-place: %s\n", e.what());
    return 1;
  }
}
