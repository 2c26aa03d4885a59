#include "tools/viz/view_frame.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>

#include "daemon/inputs/input_validation.hpp"
#include "daemon/planner_loop/human_prediction.hpp"
#include "tools/cli/status_view.hpp"
#include "tools/viz/frame_json.hpp"

namespace cosmik::viz {
namespace {

using nlohmann::json;

Eigen::Vector3d vec3(const double (&p)[3]) { return {p[0], p[1], p[2]}; }
Eigen::Vector3d vec3(const std::vector<double>& p) { return {p[0], p[1], p[2]}; }

double secondsBetween(std::int64_t from_us, std::int64_t to_us) { return static_cast<double>(to_us - from_us) * 1e-6; }

mppi::Scene fromSceneMessage(const scene_t& s) {
  mppi::Scene out;
  for (int i = 0; i < s.n_capsules; ++i)
    out.capsules.push_back({vec3(s.capsule_p_a_m[i]), vec3(s.capsule_p_b_m[i]), s.capsule_radius_m[i]});
  for (int i = 0; i < s.n_spheres; ++i) out.spheres.push_back({vec3(s.sphere_center_m[i]), s.sphere_radius_m[i]});
  for (int i = 0; i < s.n_boxes; ++i) {
    const auto& q = s.box_quat_wxyz[i];
    geometry::Box box;
    box.X_frame_box = Eigen::Translation3d(vec3(s.box_center_m[i])) * Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
    box.half_extents = vec3(s.box_half_extents_m[i]);
    out.boxes.push_back(box);
  }
  return out;
}

/// The person's capsules as seen, added to `scene`.
void appendPerson(const human_capsules_t& m, mppi::Scene& scene) {
  for (int i = 0; i < m.n_capsules; ++i) scene.capsules.push_back({vec3(m.p_a_m[i]), vec3(m.p_b_m[i]), m.radius_m[i]});
}

/// The daemon's check of a human frame as it arrived at `receive_us` (wall clock): "" or why the
/// daemon refuses it; `out` is the frame as the daemon's motion predictor takes it.
std::string checkAsReceived(const human_capsules_t& m, const daemon::HumanInputConfig& config, std::int64_t receive_us,
                            daemon::HumanFrame& out) {
  // The predictor only takes differences of times: the wall clock serves as the monotonic one.
  return daemon::checkHumanCapsules(m, config, daemon::ReceiveTime{receive_us * 1000, receive_us}, out);
}

}  // namespace

ViewFrameBuilder::ViewFrameBuilder(const daemon::DaemonConfig& config, ChartSettings chart)
    : config_(config), chart_(chart), robot_view_(config.robot) {}

std::int64_t ViewFrameBuilder::captureUs(const human_capsules_t& frame) const {
  for (const auto& s : config_.human.sources)
    if (s.name == frame.source) return frame.utime - s.clock_offset.count();
  return frame.utime;
}

json ViewFrameBuilder::build(const ChannelStore& store, std::int64_t t_us) {
  json out;
  out["t_us"] = t_us;
  out["counts"] = {{"robot_state", store.robot_state.received()}, {"plan", store.plan.received()},
                   {"status", store.status.received()},           {"human", store.human.received()},
                   {"scene", store.scene.received()},             {"goal", store.goal.received()},
                   {"rollouts", store.rollouts.received()},
                   {"rejected", store.rejected()}};
  out["margin_m"] = config_.planner.safety_margin_m;
  std::string scene_source;
  mppi::Scene obstacles = sceneAt(store, t_us, scene_source);
  out["scene"] = sceneJson(obstacles, scene_source);
  out["human"] = human(store, t_us, obstacles);
  out["robot"] = robot(store, t_us, obstacles);
  out["plan"] = plan(store, t_us);
  out["rollouts"] = rollouts(store, t_us);
  out["goal"] = goal(store, t_us);
  const auto* st = store.status.newestAt(t_us);
  if (st == nullptr) {
    out["status"] = nullptr;
  } else {
    const status_t& s = st->msg;
    out["status"] = {{"age_s", rounded(secondsBetween(st->t_us, t_us))},
                     {"phase", cli::phaseName(s.phase)},
                     {"mode", cli::modeName(s.mode)},
                     {"goal_state", cli::goalStateName(s.goal_state)},
                     {"goal_id", s.goal_id},
                     {"goals_reached", s.goals_reached},
                     {"fault", cli::faultFlagNames(s.fault_flags)},
                     {"fault_text", s.fault_text},
                     {"last_rejection", s.last_rejection},
                     {"separation_m", rounded(s.separation_m)},
                     {"protective_separation_m", rounded(s.protective_separation_m)},
                     {"speed_scale", rounded(s.speed_scale)},
                     {"human_source", s.human_source},
                     {"contact_brakes", s.contact_brakes}};
  }
  out["chart"] = chart(store, t_us);
  return out;
}

mppi::Scene ViewFrameBuilder::sceneAt(const ChannelStore& store, std::int64_t t_us, std::string& source) const {
  // A scene_t replaces the configured scene in the daemon once accepted; the viewer cannot tell
  // whether it was (its signature is the daemon's to check), so it says where the scene came from.
  const auto* sc = store.scene.newestAt(t_us);
  source = sc != nullptr ? "COSMIK_SCENE (unverified)" : "config";
  return sc != nullptr ? fromSceneMessage(sc->msg) : config_.static_scene;
}

json ViewFrameBuilder::human(const ChannelStore& store, std::int64_t t_us, mppi::Scene& obstacles) const {
  const auto* newest = store.human.newestAt(t_us);
  if (newest == nullptr) return nullptr;
  const human_capsules_t& m = newest->msg;
  const double age_s = std::max(0.0, secondsBetween(captureUs(m), t_us));
  const auto& h = config_.human;
  const double inflation_m = h.inflate_by_age ? std::min(age_s * h.speed_bound_m_s, h.max_inflation_m) : 0.0;

  // The daemon's own motion fit over the newest frames of this source gives the predicted copies:
  // each capsule the planner predicts (moving, or resting and grown) as it expects it lookahead_s
  // after now.
  daemon::HumanMotionPredictor predictor(h.prediction, h.speed_bound_m_s, std::chrono::duration<double>(h.max_age).count());
  daemon::HumanFrame frame;
  store.human.forEachNewest(t_us, h.prediction.window_frames, [&](const auto& e) {
    if (e.msg.source == m.source && checkAsReceived(e.msg, h, e.t_us, frame).empty()) predictor.observe(frame);
  });
  const std::string refused = checkAsReceived(m, h, newest->t_us, frame);

  mppi::Scene seen;
  appendPerson(m, seen);
  appendPerson(m, obstacles);
  json capsules = json::array();
  for (int i = 0; i < m.n_capsules; ++i) {
    json row = capsuleRow(seen.capsules[static_cast<std::size_t>(i)]);
    row.push_back(m.body_part[i]);
    capsules.push_back(row);
  }
  // The fit's newest frame is this one only when the daemon takes it.
  std::vector<mppi::MovingCapsule> moving;
  if (refused.empty()) predictor.appendPredicted(0, moving);
  predictor.setExtrapolation(age_s, seen);
  json predicted = json::array();
  for (const auto& mc : moving) {
    if (mc.index >= m.n_capsules) continue;
    predicted.push_back(capsuleRow(seen.capsuleAt(mc, h.prediction.lookahead_s)));
  }
  return {{"age_s", rounded(age_s)},         {"inflation_m", rounded(inflation_m)},
          {"max_age_s", std::chrono::duration<double>(h.max_age).count()},
          {"source", m.source},              {"sequence", m.sequence},
          {"capsules", capsules},            {"predicted", predicted},
          {"lookahead_s", h.prediction.lookahead_s},
          {"refused", refused}};  // the daemon's reason to refuse this frame, "" when it takes it
}

json ViewFrameBuilder::robot(const ChannelStore& store, std::int64_t t_us, const mppi::Scene& obstacles) {
  const auto* rs = store.robot_state.newestAt(t_us);
  if (rs == nullptr || rs->msg.n_joints != robot_view_.dof()) return nullptr;
  const Eigen::VectorXd q_rad = Eigen::Map<const Eigen::VectorXd>(rs->msg.q_rad.data(), rs->msg.n_joints);
  json capsules = json::array();
  for (const PlacedCapsule& p : robot_view_.place(q_rad, obstacles)) {
    json row = capsuleRow(p.capsule_world);
    row.push_back(rounded(p.clearance_m));
    capsules.push_back(row);
  }
  return {{"capsules", capsules},
          {"tcp", point(robot_view_.p_world_tcp(q_rad))},
          {"mode", cli::modeName(rs->msg.mode)},
          {"age_s", rounded(secondsBetween(rs->t_us, t_us))}};
}

json ViewFrameBuilder::plan(const ChannelStore& store, std::int64_t t_us) {
  const auto* pl = store.plan.newestAt(t_us);
  if (pl == nullptr) return nullptr;
  const plan_t& p = pl->msg;
  json path = json::array();
  if (p.n_joints == robot_view_.dof()) {
    for (int s = 0; s < p.n_stages; ++s)
      path.push_back(point(robot_view_.p_world_tcp(Eigen::Map<const Eigen::VectorXd>(p.q_rad[s].data(), p.n_joints))));
  }
  return {{"tcp_path", path},
          {"min_clearance_m", rounded(p.min_clearance_m)},
          {"compute_ms", rounded(p.compute_time_s * 1e3)},
          {"sequence", p.sequence},
          {"goal_id", p.goal_id},
          {"n_rollouts", p.n_rollouts},
          {"scoring", p.scoring == plan_t::SCORING_CAT ? "cat" : "vanilla"},
          {"age_s", rounded(secondsBetween(pl->t_us, t_us))}};
}

json ViewFrameBuilder::rollouts(const ChannelStore& store, std::int64_t t_us) const {
  const auto* ro = store.rollouts.newestAt(t_us);
  if (ro == nullptr) return nullptr;
  const rollouts_t& m = ro->msg;
  json paths = json::array(), weight = json::array(), survival = json::array();
  for (int r = 0; r < m.n_rollouts; ++r) {
    json path = json::array();
    for (const std::vector<double>& p : m.p_world_tcp_m[static_cast<std::size_t>(r)])
      path.push_back(point(Eigen::Vector3d(p[0], p[1], p[2])));
    paths.push_back(std::move(path));
    weight.push_back(rounded(m.weight[static_cast<std::size_t>(r)]));
    survival.push_back(rounded(m.survival[static_cast<std::size_t>(r)]));
  }
  return {{"plan_sequence", m.plan_sequence}, {"paths", paths},   {"weight", weight},
          {"survival", survival},           {"age_s", rounded(secondsBetween(ro->t_us, t_us))}};
}

json ViewFrameBuilder::goal(const ChannelStore& store, std::int64_t t_us) {
  // The goal drawn is the one the daemon reports pursuing (or last reached): goal_t messages the
  // daemon refused never show. Without a status yet, the newest goal seen.
  const auto* st = store.status.newestAt(t_us);
  if (st != nullptr && st->msg.goal_state == status_t::GOAL_NONE) return nullptr;
  const goal_t* chosen = nullptr;
  store.goal.forEachBetween(std::numeric_limits<std::int64_t>::min(), t_us, [&](const auto& e) {
    if (st == nullptr || e.msg.goal_id == st->msg.goal_id) chosen = &e.msg;
  });
  if (chosen == nullptr) return nullptr;
  const goal_t& g = *chosen;
  const bool joint_goal = g.type == goal_t::TYPE_JOINT;
  Eigen::Isometry3d X_world_tcp = Eigen::Isometry3d::Identity();
  if (joint_goal) {
    if (g.n_joints != robot_view_.dof()) return nullptr;
    X_world_tcp = robot_view_.X_world_tcp(Eigen::Map<const Eigen::VectorXd>(g.q_rad.data(), g.n_joints));
  } else {
    X_world_tcp = Eigen::Translation3d(vec3(g.p_frame_ee_m)) *
                  Eigen::Quaterniond(g.quat_frame_ee_wxyz[0], g.quat_frame_ee_wxyz[1], g.quat_frame_ee_wxyz[2],
                                     g.quat_frame_ee_wxyz[3]).normalized();
  }
  const Eigen::Quaterniond q(X_world_tcp.rotation());
  return {{"id", g.goal_id},
          {"joint_goal", joint_goal},
          {"p_world_tcp", point(X_world_tcp.translation())},
          {"quat_wxyz", {rounded(q.w()), rounded(q.x()), rounded(q.y()), rounded(q.z())}},
          {"tolerance_m", joint_goal ? json(nullptr) : rounded(g.position_tolerance_m)}};
}

const ViewFrameBuilder::KinematicRow& ViewFrameBuilder::kinematicRow(const ChannelStore& store, std::int64_t row_us) {
  if (const auto it = kinematic_rows_.find(row_us); it != kinematic_rows_.end()) return it->second;
  KinematicRow row;
  const auto* rs = store.robot_state.newestAt(row_us);
  if (rs != nullptr && row_us - rs->t_us <= static_cast<std::int64_t>(chart_.stale_s * 1e6) &&
      rs->msg.n_joints == robot_view_.dof()) {
    const auto n = rs->msg.n_joints;
    const Eigen::VectorXd q_rad = Eigen::Map<const Eigen::VectorXd>(rs->msg.q_rad.data(), n);
    std::string source;
    mppi::Scene obstacles = sceneAt(store, row_us, source);
    if (const auto* h = store.human.newestAt(row_us)) appendPerson(h->msg, obstacles);
    row.clearance_m = std::numeric_limits<double>::infinity();
    for (const PlacedCapsule& p : robot_view_.place(q_rad, obstacles)) row.clearance_m = std::min(row.clearance_m, p.clearance_m);
    row.tcp_speed_m_s = robot_view_.tcpSpeed(q_rad, Eigen::Map<const Eigen::VectorXd>(rs->msg.v_rad_s.data(), n));
  }
  return kinematic_rows_.emplace(row_us, row).first->second;
}

json ViewFrameBuilder::chart(const ChannelStore& store, std::int64_t t_us) {
  // Rows on a fixed grid of absolute times, the newest at or before t_us; each series takes its
  // newest sample at or before the row, unless that is older than stale_s.
  const auto step_us = static_cast<std::int64_t>(chart_.step_s * 1e6);
  const auto stale_us = static_cast<std::int64_t>(chart_.stale_s * 1e6);
  const int rows = static_cast<int>(chart_.window_s / chart_.step_s) + 1;
  const std::int64_t newest_row_us = t_us - t_us % step_us;
  const std::int64_t oldest_row_us = newest_row_us - (rows - 1) * step_us;
  kinematic_rows_.erase(kinematic_rows_.begin(), kinematic_rows_.lower_bound(oldest_row_us));
  kinematic_rows_.erase(kinematic_rows_.upper_bound(newest_row_us), kinematic_rows_.end());  // a log seeked back
  json t_s = json::array(), clearance = json::array(), plan_clearance = json::array(), separation = json::array(),
       tcp_speed = json::array(), plan_ms = json::array(), loop_p99_ms = json::array();
  const auto fresh = [&](const auto* e, std::int64_t row_us) { return e != nullptr && row_us - e->t_us <= stale_us; };
  for (std::int64_t row_us = oldest_row_us; row_us <= newest_row_us; row_us += step_us) {
    t_s.push_back(rounded(secondsBetween(t_us, row_us)));
    const auto* pl = store.plan.newestAt(row_us);
    const auto* st = store.status.newestAt(row_us);
    const KinematicRow& k = kinematicRow(store, row_us);
    clearance.push_back(rounded(k.clearance_m));
    tcp_speed.push_back(rounded(k.tcp_speed_m_s));
    plan_clearance.push_back(fresh(pl, row_us) ? rounded(pl->msg.min_clearance_m) : json(nullptr));
    plan_ms.push_back(fresh(pl, row_us) ? rounded(pl->msg.compute_time_s * 1e3) : json(nullptr));
    // separation_m < 0: nobody seen.
    separation.push_back(fresh(st, row_us) && st->msg.separation_m >= 0.0 ? rounded(st->msg.separation_m) : json(nullptr));
    loop_p99_ms.push_back(fresh(st, row_us) ? rounded(st->msg.loop_latency_p99_s * 1e3) : json(nullptr));
  }
  return {{"t_s", t_s},
          {"clearance_m", clearance},
          {"plan_clearance_m", plan_clearance},
          {"separation_m", separation},
          {"tcp_speed_m_s", tcp_speed},
          {"plan_ms", plan_ms},
          {"loop_latency_p99_ms", loop_p99_ms}};
}

}  // namespace cosmik::viz
