#include "tools/bench/paper_report.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "tools/bench/paper_table.hpp"

namespace cosmik::bench {
namespace {

std::string methodTitle(const std::string& method) {
  if (method == "gbmpc") return "GB-MPC";
  if (method == "vanilla") return "Vanilla MPPI";
  if (method == "cosmik") return "COSMIK-MPPI";
  return method;
}

std::string number(double x, const char* format) {
  if (!std::isfinite(x)) return "–";
  char s[32];
  std::snprintf(s, sizeof s, format, x);
  return s;
}

/// One table row's cells: the scenario, the method, then per metric "ours (paper)".
struct Cells {
  std::string scenario, method;
  std::string metric[5];
};

Cells cells(const RunRecord& run, const char* dash) {
  const Aggregate a = aggregate(run);
  const std::optional<PaperRow> p = paperRow(run.scenario, run.method);
  const double ours[5] = {a.success_rate, a.dist_cm, a.min_dist_mean_cm, a.smoothness, a.plan_ms.mean};
  const double paper[5] = {p ? p->success : NAN, p ? p->dist_to_target_cm : NAN, p ? p->dist_to_obstacle_cm : NAN,
                           p ? p->smoothness : NAN, p ? p->comp_time_ms : NAN};
  const char* formats[5] = {"%.2f", "%.2f", "%.2f", "%.1f", "%.1f"};
  Cells c{run.scenario, methodTitle(run.method), {}};
  for (int k = 0; k < 5; ++k) {
    // A scenario without obstacles has no distance to them, in the paper and here.
    const bool no_obstacle = k == 2 && !std::isfinite(ours[k]);
    const std::string mine = no_obstacle ? dash : number(ours[k], formats[k]);
    c.metric[k] = mine + " (" + (p && std::isfinite(paper[k]) ? number(paper[k], formats[k]) : dash) + ")";
  }
  return c;
}

constexpr const char* kMetricTitles[5] = {"Success Rate", "Dist. to Target (cm)", "Dist. to Obst. (cm)",
                                          "Smoothness", "Comp. Time (ms)"};

constexpr const char* kNotes =
    "Each cell: ours (the paper's Table I). Dist. to Obst.: mean over trials of the smallest clearance; Comp. "
    "Time: mean planner wall time per step. The smoothness columns measure different things (ours: sum "
    "|dtau|^2 of the 1 kHz joint torques in N^2 m^2), and our scenarios 4-6 follow the paper's descriptions, not "
    "its geometry (it gives no dimensions), so compare those rows by their ordering, not their values. Every "
    "scenario stands in the work cell (the table and two boxes), so Dist. to Obst. counts them too, in sc. 1 as well.";

}  // namespace

std::string paperTableMarkdown(const std::vector<RunRecord>& runs) {
  std::ostringstream os;
  os << "| Sc. | Method |";
  for (const char* t : kMetricTitles) os << ' ' << t << " |";
  os << "\n|---|---|---|---|---|---|---|\n";
  for (const RunRecord& run : runs) {
    const Cells c = cells(run, "–");
    os << "| " << c.scenario << " | " << c.method << " |";
    for (const std::string& m : c.metric) os << ' ' << m << " |";
    os << '\n';
  }
  os << '\n' << kNotes << '\n';
  return os.str();
}

std::string paperTableLatex(const std::vector<RunRecord>& runs) {
  std::ostringstream os;
  os << "% " << kNotes << "\n"
     << "\\begin{tabular}{@{} l l c c c c c @{}}\n\\toprule\n\\textbf{Sc.} & \\textbf{Method}";
  for (const char* t : kMetricTitles) os << " & \\textbf{" << t << '}';
  os << " \\\\\n\\midrule\n";
  std::string last_scenario;
  for (const RunRecord& run : runs) {
    const Cells c = cells(run, "--");
    if (!last_scenario.empty() && c.scenario != last_scenario) os << "\\addlinespace\n";
    std::string scenario = c.scenario;
    for (std::size_t i = 0; (i = scenario.find('_', i)) != std::string::npos; i += 2) scenario.replace(i, 1, "\\_");
    os << (c.scenario == last_scenario ? std::string() : scenario) << " & " << c.method;
    for (const std::string& m : c.metric) os << " & " << m;
    os << " \\\\\n";
    last_scenario = c.scenario;
  }
  os << "\\bottomrule\n\\end{tabular}\n";
  return os.str();
}

nlohmann::json reportFigureData(const std::vector<RunRecord>& runs) {
  nlohmann::json out = nlohmann::json::array();
  for (const RunRecord& run : runs) {
    std::vector<double> plan_ms;
    for (const EpisodeResult& t : run.trials) plan_ms.insert(plan_ms.end(), t.plan_ms.begin(), t.plan_ms.end());
    out.push_back({{"scenario", run.scenario},
                   {"method", run.method},
                   {"method_title", methodTitle(run.method)},
                   {"plan_ms", plan_ms},
                   {"trajectories", run.trajectory_csvs}});
  }
  return out;
}

}  // namespace cosmik::bench
