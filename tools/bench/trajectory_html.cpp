#include "tools/bench/trajectory_html.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "tools/viz/frame_json.hpp"
#include "tools/viz/recording_page.hpp"
#include "tools/viz/robot_view.hpp"

namespace cosmik::bench {
namespace {

using nlohmann::json;

/// The trajectory CSV's rows, cells by column name.
class TrajectoryCsvReader {
 public:
  explicit TrajectoryCsvReader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw std::runtime_error("--html: cannot read " + path);
    std::string header;
    std::getline(in_, header);
    std::stringstream cells(header);
    std::string name;
    for (int i = 0; std::getline(cells, name, ','); ++i) columns_[name] = i;
  }

  [[nodiscard]] int column(const std::string& name) const {
    const auto it = columns_.find(name);
    if (it == columns_.end()) throw std::runtime_error("--html: " + path_ + " has no column " + name);
    return it->second;
  }

  /// The next row's cells; false at the end.
  bool next(std::vector<std::string>& cells) {
    std::string line;
    if (!std::getline(in_, line)) return false;
    cells.clear();
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    if (cells.size() != columns_.size()) throw std::runtime_error("--html: " + path_ + ": a row of " + std::to_string(cells.size()) + " cells");
    return true;
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::map<std::string, int> columns_;
};

double number(const std::vector<std::string>& cells, int column) { return std::stod(cells[static_cast<std::size_t>(column)]); }

json goalJson(const ScenarioGoal& g) {
  const Eigen::Quaterniond q = g.R_world_tcp.value_or(Eigen::Quaterniond::Identity());
  return {{"id", 0},
          {"joint_goal", false},
          {"p_world_tcp", viz::point(g.p_world_tcp)},
          {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"tolerance_m", g.tolerance_m}};
}

}  // namespace

void writeTrajectoryHtml(const Scenario& scenario, const daemon::DaemonConfig& config, const TrajectoryHtml& out) {
  const model::RobotDescription& robot = config.robot;
  const int dof = robot.model.dof();
  TrajectoryCsvReader csv(out.csv_path);
  const int t_col = csv.column("t_s"), q_col = csv.column("q1"), v_col = csv.column("v1");
  const int clearance_col = csv.column("min_clearance_m"), goal_col = csv.column("goal_index"), mode_col = csv.column("mode");
  viz::RobotView view(robot);

  json frames = json::array(), trail = json::array();
  json chart_t = json::array(), chart_clearance = json::array(), chart_speed = json::array();
  // The moving capsules are the scenario's people: drawn as such, fresh (the bench's estimator
  // latency is the daemon's business, not the drawing's).
  const std::size_t n_static = scenario.static_scene.capsules.size();
  std::vector<std::string> cells;
  double next_frame_s = 0.0;
  Eigen::VectorXd q_rad(dof), v_rad_s(dof);
  while (csv.next(cells)) {
    const double t_s = number(cells, t_col);
    if (t_s + 1e-9 < next_frame_s) continue;
    next_frame_s += out.frame_period_s;
    for (int j = 0; j < dof; ++j) {
      q_rad[j] = number(cells, q_col + j);
      v_rad_s[j] = number(cells, v_col + j);
    }
    const mppi::Scene obstacles = scenario.sceneAt(t_s);
    json robot_rows = json::array();
    for (const viz::PlacedCapsule& p : view.place(q_rad, obstacles)) {
      json row = viz::capsuleRow(p.capsule_world);
      row.push_back(viz::rounded(p.clearance_m));
      robot_rows.push_back(row);
    }
    json people = json::array();
    for (std::size_t i = n_static; i < obstacles.capsules.size(); ++i) people.push_back(viz::capsuleRow(obstacles.capsules[i]));
    const Eigen::Vector3d tcp = view.p_world_tcp(q_rad);
    const double clearance_m = number(cells, clearance_col);
    const auto goal_index = static_cast<std::size_t>(number(cells, goal_col));
    const std::string& mode = cells[static_cast<std::size_t>(mode_col)];
    std::ostringstream note;
    note.precision(3);
    note << "t " << std::fixed << std::setprecision(2) << t_s << " s, goal " << goal_index + 1 << "/" << scenario.goals.size()
         << ", mode " << mode << ", clearance " << std::setprecision(1) << clearance_m * 100 << " cm";
    frames.push_back({{"t_s", viz::rounded(t_s)},
                      {"note", note.str()},
                      {"margin_m", config.planner.safety_margin_m},
                      {"robot", {{"capsules", robot_rows}, {"tcp", viz::point(tcp)}, {"mode", mode}}},
                      {"human", people.empty() ? json(nullptr)
                                               : json{{"age_s", 0.0}, {"inflation_m", 0.0}, {"max_age_s", 1.0},
                                                      {"capsules", people}, {"predicted", json::array()}}},
                      {"scene", viz::sceneJson(scenario.static_scene, scenario.name)},
                      {"plan", nullptr},
                      {"goal", goal_index < scenario.goals.size() ? goalJson(scenario.goals[goal_index]) : json(nullptr)},
                      {"status", nullptr},
                      {"chart", nullptr}});
    trail.push_back(viz::point(tcp));
    chart_t.push_back(viz::rounded(t_s));
    chart_clearance.push_back(viz::rounded(clearance_m));
    chart_speed.push_back(viz::rounded(view.tcpSpeed(q_rad, v_rad_s)));
  }
  if (frames.empty()) throw std::runtime_error("--html: " + out.csv_path + " holds no row");
  const json recording = {{"title", out.title},
                          {"frames", frames},
                          {"trail", trail},
                          {"chart", {{"t_s", chart_t}, {"clearance_m", chart_clearance}, {"tcp_speed_m_s", chart_speed}}}};
  std::ofstream html(out.html_path, std::ios::binary);
  if (!html) throw std::runtime_error("--html: cannot write " + out.html_path);
  html << viz::recordingPage(out.web_root, recording);
  if (!html) throw std::runtime_error("--html: writing " + out.html_path + " failed");
}

}  // namespace cosmik::bench
