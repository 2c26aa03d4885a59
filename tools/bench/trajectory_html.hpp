#pragma once
// `cosmik-bench --trajectory DIR --html`: per trial, one self-contained HTML file that replays the
// trial in any browser (the cosmik-viz page with the frames embedded, tools/viz/recording_page.hpp):
// the robot capsules coloured by their clearance, the scenario's obstacles and moving capsules,
// the goals, the TCP's path, and a chart of clearance and TCP speed over the episode. Built from
// the trial's trajectory CSV, so the file shows exactly what the CSV holds.
#include <string>

#include "daemon/config/daemon_config.hpp"
#include "tools/bench/scenario.hpp"

namespace cosmik::bench {

struct TrajectoryHtml {
  std::string csv_path;    ///< the trial's trajectory (runEpisode's EpisodeOptions::trajectory_csv)
  std::string html_path;   ///< written
  std::string title;       ///< e.g. "s2_capsule cosmik seed 1: success, min clearance 4.1 cm"
  std::string web_root;    ///< the bundled page (tools/viz/web_root.hpp)
  double frame_period_s = 0.04;  ///< one frame per 40 ms of simulated time (25 fps at 1x)
};

/// Writes `out.html_path`. Throws std::runtime_error naming the file that cannot be read or
/// written, or the CSV column that is missing.
void writeTrajectoryHtml(const Scenario& scenario, const daemon::DaemonConfig& config, const TrajectoryHtml& out);

}  // namespace cosmik::bench
