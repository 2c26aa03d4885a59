#pragma once
// One frame of the page, as JSON: everything drawn at one instant, built from the received
// messages at or before it. The page only draws; every position is in the world (robot base)
// frame [m], computed here with the project's kinematics and the daemon's own settings (its
// robot, static scene, human inflation and motion prediction, planner margin).
//
//   {"t_us", "counts": {robot_state, plan, status, human, scene, goal, rollouts, rejected} (messages so far),
//    "robot": {"capsules": [[ax, ay, az, bx, by, bz, radius, clearance]], "tcp": [x, y, z], "mode"} | null,
//    "human": {"age_s", "inflation_m", "max_age_s", "source", "capsules": [[ax .. bz, radius, body_part]],
//              "predicted": [[ax .. bz, radius]], "refused": the daemon's check's reason or ""} | null,
//    "scene": {"source", "capsules": [[...]], "spheres": [[cx, cy, cz, r]], "boxes": [[cx, cy, cz, qw, qx, qy, qz, hx, hy, hz]]},
//    "plan": {"tcp_path": [[x, y, z]], "min_clearance_m", "compute_ms", "sequence", "goal_id", "n_rollouts"} | null,
//    "rollouts": {"plan_sequence", "paths": [[[x, y, z]] per stage] per rollout, "weight": [...],
//                 "survival": [...], "age_s"} | null (none received: the daemon's
//                 lcm.rollouts_rate_hz is 0); like the plan, the newest stays until replaced,
//    "goal": {"id", "p_world_tcp": [x, y, z], "quat_wxyz": [w, x, y, z], "joint_goal"} | null,
//    "status": {"phase", "mode", "goal_state", "goal_id", "fault", "fault_text", ...} | null,
//    "margin_m", "chart": {"t_s": [...] (before t_us), "clearance_m", "plan_clearance_m", "separation_m",
//                          "tcp_speed_m_s", "plan_ms", "loop_latency_p99_ms"}}
// "clearance" is the robot's exact clearance to the scene and the person as last seen (not grown).
#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "daemon/config/daemon_config.hpp"
#include "tools/viz/channel_store.hpp"
#include "tools/viz/robot_view.hpp"

namespace cosmik::viz {

struct ChartSettings {
  double window_s = 30.0;  ///< how far back the strip chart reaches. [s]
  double step_s = 0.1;     ///< one chart row per step. [s]
  double stale_s = 1.0;    ///< a sample older than this at a row leaves the row empty. [s]
};

class ViewFrameBuilder {
 public:
  /// Keeps a reference to `config` (its robot in particular).
  ViewFrameBuilder(const daemon::DaemonConfig& config, ChartSettings chart);

  /// The frame at `t_us` (wall clock, or a log's event time). [us]
  [[nodiscard]] nlohmann::json build(const ChannelStore& store, std::int64_t t_us);

 private:
  /// A chart row's values that need the kinematics, computed once per row (rows sit on a fixed
  /// grid of absolute times, and what was received up to a past instant no longer changes).
  struct KinematicRow {
    double clearance_m = std::numeric_limits<double>::quiet_NaN();    ///< robot to the obstacles (NaN: no state)
    double tcp_speed_m_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN: no state
  };

  /// The scene shown at `t_us` (the newest scene_t, else the config's) and where it came from.
  [[nodiscard]] mppi::Scene sceneAt(const ChannelStore& store, std::int64_t t_us, std::string& source) const;
  [[nodiscard]] nlohmann::json human(const ChannelStore& store, std::int64_t t_us, mppi::Scene& obstacles) const;
  [[nodiscard]] nlohmann::json robot(const ChannelStore& store, std::int64_t t_us, const mppi::Scene& obstacles);
  [[nodiscard]] nlohmann::json plan(const ChannelStore& store, std::int64_t t_us);
  [[nodiscard]] nlohmann::json goal(const ChannelStore& store, std::int64_t t_us);
  [[nodiscard]] nlohmann::json rollouts(const ChannelStore& store, std::int64_t t_us) const;
  [[nodiscard]] nlohmann::json chart(const ChannelStore& store, std::int64_t t_us);
  [[nodiscard]] const KinematicRow& kinematicRow(const ChannelStore& store, std::int64_t row_us);
  /// Capture time of a human frame on this host's wall clock (the source's configured offset
  /// removed). [us]
  [[nodiscard]] std::int64_t captureUs(const human_capsules_t& frame) const;

  const daemon::DaemonConfig& config_;
  ChartSettings chart_;
  RobotView robot_view_;
  std::map<std::int64_t, KinematicRow> kinematic_rows_;  ///< by row time [us], the chart's window
};

}  // namespace cosmik::viz
