// cosmik-pick-place: runs the pick-and-place sequence against a running cosmikd and reports
// (the main job of tools/demo). Exit 0: every goal reached without a collision; 1: a goal failed;
// 2: a collision (true clearance < 0).
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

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
  app.add_option("--lcm-url", options.lcm_url, "LCM URL")->capture_default_str();
  app.add_option("--key-file", options.key_file, "operator key that signs the goals")->capture_default_str();
  app.add_option("--truth-channel", options.truth_channel, "noise-free human capsules (cosmik-human)")->capture_default_str();
  app.add_option("--goal-timeout-s", options.goal_timeout_s, "per goal")->capture_default_str();
  app.add_option("--timeline", options.timeline_csv, "CSV of clearance and TCP speed over time");
  app.add_option("--json", json_path, "summary as JSON");
  std::string cell_path;
  app.add_option("--robot", robot_yaml, "robot YAML (default: planner/robots/panda/panda.yaml)");
  app.add_option("--cell", cell_path, "the goals (default: tools/pick_place/cells/<robot>.yaml)");
  app.add_flag("--allow-contact-at-rest", contact_at_rest_allowed,
               "a person who touches the arm at rest is reported, not failed (contact while it moves always fails)");
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (robot_yaml.empty()) robot_yaml = model::defaultRobotYaml();
    const model::RobotDescription robot = model::loadRobotDescription(robot_yaml);
    const pick_place::Cell cell = pick_place::loadCell(cell_path.empty() ? pick_place::cellPathFor(robot_yaml) : cell_path);
    pick_place::PickPlaceRun run(robot, options);
    const pick_place::RunSummary s = run.run(cell.goals, g_stop);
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
