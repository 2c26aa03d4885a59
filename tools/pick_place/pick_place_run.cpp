#include "tools/pick_place/pick_place_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <thread>
#include <utility>

#include "cosmik/command_t.hpp"
#include "cosmik/goal_t.hpp"
#include "lcmtypes/wire_check.hpp"
#include "planner/geometry/segment_distance.hpp"
#include "planner/model/kinematics.hpp"
#include "tools/common/wall_clock.hpp"

namespace cosmik::pick_place {
namespace {

double percentile(std::vector<double> v, double fraction) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(v.size()))) - 1;
  return v[std::min(k, v.size() - 1)];
}

const char* modeName(int mode) {
  static const char* names[] = {"hold", "tracking", "stopping", "fault", "disabled"};
  return mode >= 0 && mode < 5 ? names[mode] : "?";
}

}  // namespace

PickPlaceRun::PickPlaceRun(const model::RobotDescription& robot, RunOptions options)
    : robot_(robot),
      options_(std::move(options)),
      lcm_(options_.lcm_url),
      signer_(lcmtypes::loadOperatorKey(options_.key_file, /*require_private=*/false), "cosmik-pick-place"),
      probe_(robot),
      min_clearance_m_(std::numeric_limits<double>::infinity()),
      min_clearance_moving_m_(std::numeric_limits<double>::infinity()) {
  if (!lcm_.good()) throw std::runtime_error("LCM: cannot open " + options_.lcm_url);
  lcm_.subscribe(options_.state_channel, &PickPlaceRun::onState, this);
  lcm_.subscribe(options_.status_channel, &PickPlaceRun::onStatus, this);
  lcm_.subscribe(options_.plan_channel, &PickPlaceRun::onPlan, this);
  lcm_.subscribe(options_.truth_channel, &PickPlaceRun::onTruth, this);
}

void PickPlaceRun::onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  robot_state_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok || m.n_joints != robot_.model.dof()) return;
  ++states_;
  Eigen::VectorXd q(m.n_joints);
  for (int j = 0; j < m.n_joints; ++j) q[j] = m.q_rad[static_cast<std::size_t>(j)];
  const mppi::Clearance c = probe_.evaluate(q, human_);
  const double clearance = have_human_ ? c.scene_m : std::numeric_limits<double>::infinity();
  min_clearance_m_ = std::min(min_clearance_m_, clearance);
  if (clearance < 0.0) collided_ = true;
  double joint_speed2 = 0.0;
  for (int j = 0; j < m.n_joints; ++j) joint_speed2 += m.v_rad_s[static_cast<std::size_t>(j)] * m.v_rad_s[static_cast<std::size_t>(j)];
  if (std::sqrt(joint_speed2) >= kArmAtRest_rad_s) {
    min_clearance_moving_m_ = std::min(min_clearance_moving_m_, clearance);
    if (clearance < 0.0) collided_moving_ = true;
  }
  const Eigen::Vector3d tcp = probe_.X_world_tcp().translation();
  Eigen::VectorXd v(m.n_joints);
  for (int j = 0; j < m.n_joints; ++j) v[j] = m.v_rad_s[static_cast<std::size_t>(j)];
  model::forwardKinematics(robot_.model, q, X_world_body_);
  model::frameJacobian(robot_.model, X_world_body_, robot_.tcp_frame, J_world_tcp_);
  const double speed = (J_world_tcp_.topRows<3>() * v).norm();
  double tcp_person_m = std::numeric_limits<double>::infinity();
  for (const geometry::Capsule& h : human_.capsules) {
    const double t = geometry::closestParameterPointSegment(tcp, h.p0, h.p1);
    tcp_person_m = std::min(tcp_person_m, (tcp - (h.p0 + t * (h.p1 - h.p0))).norm() - h.radius);
  }
  if (have_human_ && tcp_person_m <= kNearPerson_m) max_tcp_speed_near_person_m_s_ = std::max(max_tcp_speed_near_person_m_s_, speed);
  if (clearance <= kNearPerson_m) max_tcp_speed_arm_near_person_m_s_ = std::max(max_tcp_speed_arm_near_person_m_s_, speed);
  const double separation = m.separation_m < 0.0 ? std::numeric_limits<double>::infinity() : m.separation_m;
  if (separation < min_separation_m_) {
    min_separation_m_ = separation;
    protective_separation_at_min_m_ = m.protective_separation_m;
  }
  min_speed_scale_ = std::min(min_speed_scale_, m.speed_scale);
  // The status columns come from the newest status_t (20 ms apart): why the arm did what it did.
  if (csv_ != nullptr)
    std::fprintf(csv_, "%.4f,%.5f,%.4f,%.3f,%d,%s,%.3f,%lld,%.4f,%.3f,%.5f,%.3f,%.5f,%.5f\n", static_cast<double>(m.utime - t0_us_) * 1e-6,
                 clearance, speed, std::sqrt(joint_speed2), goal_index_, modeName(m.mode),
                 status_ ? status_->human_capsules_age_s : -1.0, status_ ? static_cast<long long>(status_->rejected_plans) : -1LL,
                 plan_min_clearance_m_, plan_terminated_fraction_,  // clearance inf: no human seen yet
                 tcp_person_m, m.speed_scale, m.separation_m, m.protective_separation_m);
}

void PickPlaceRun::onStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  status_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  if (!m.fault_text.empty() && std::find(faults_.begin(), faults_.end(), m.fault_text) == faults_.end()) {
    faults_.push_back(m.fault_text);
    if (options_.progress) std::printf("[%6.1f s] cosmikd fault: %s\n", static_cast<double>(tools::wallClockUs() - t0_us_) * 1e-6, m.fault_text.c_str());
  }
  status_ = m;
}

void PickPlaceRun::onPlan(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  plan_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  plan_ms_.push_back(m.compute_time_s * 1e3);
  plan_min_clearance_m_ = m.min_clearance_m;
  plan_terminated_fraction_ = m.terminated_fraction;
}

void PickPlaceRun::onTruth(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  human_capsules_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  ++human_frames_;
  human_.capsules.clear();
  for (int i = 0; i < m.n_capsules; ++i) {
    const auto si = static_cast<std::size_t>(i);
    human_.capsules.push_back({Eigen::Vector3d(m.p_a_m[si][0], m.p_a_m[si][1], m.p_a_m[si][2]),
                               Eigen::Vector3d(m.p_b_m[si][0], m.p_b_m[si][1], m.p_b_m[si][2]), m.radius_m[si]});
  }
  have_human_ = true;
}

void PickPlaceRun::sendGoal(const PickPlaceGoal& g, std::int64_t id) {
  goal_t m;
  m.utime = tools::wallClockUs();
  m.goal_id = id;
  m.type = goal_t::TYPE_EE_POSE;
  m.frame_id = "world";
  for (int k = 0; k < 3; ++k) m.p_frame_ee_m[k] = g.p_world_tcp_m[k];
  m.quat_frame_ee_wxyz[0] = g.R_world_tcp.w();
  m.quat_frame_ee_wxyz[1] = g.R_world_tcp.x();
  m.quat_frame_ee_wxyz[2] = g.R_world_tcp.y();
  m.quat_frame_ee_wxyz[3] = g.R_world_tcp.z();
  m.position_tolerance_m = g.tolerance_m;
  m.orientation_tolerance_rad = g.tolerance_rad;
  m.n_joints = 0;
  m.joint_tolerance_rad = 0.0;
  const std::vector<std::uint8_t> bytes = signer_.sign(m, options_.goal_channel);
  lcm_.publish(options_.goal_channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

void PickPlaceRun::sendCommand(std::int8_t command) {
  command_t m;
  m.utime = tools::wallClockUs();
  m.command = command;
  const std::vector<std::uint8_t> bytes = signer_.sign(m, options_.command_channel);
  lcm_.publish(options_.command_channel, bytes.data(), static_cast<unsigned>(bytes.size()));
}

void PickPlaceRun::resumeAfterContact(double now_s, RunSummary& s) {
  if (options_.resume_after_contact_s < 0.0 || !status_) return;
  if (status_->contact_joint < 0) {
    contact_since_s_ = -1.0;
    return;
  }
  if (contact_since_s_ < 0.0) contact_since_s_ = now_s;
  if (now_s - contact_since_s_ < options_.resume_after_contact_s) return;
  sendCommand(command_t::COMMAND_RESUME);
  ++s.resumes_sent;
  contact_since_s_ = now_s;  // still latched after another wait: resume again
  if (options_.progress) std::printf("[%6.1f s] contact on joint %d: RESUME sent\n", now_s, status_->contact_joint + 1);
}

void PickPlaceRun::pump(double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) lcm_.handleTimeout(5);
}

RunSummary PickPlaceRun::run(const std::vector<PickPlaceGoal>& goals, const std::atomic<bool>& stop) {
  RunSummary s;
  s.goals_total = static_cast<int>(goals.size());
  t0_us_ = tools::wallClockUs();
  if (!options_.timeline_csv.empty()) {
    csv_ = std::fopen(options_.timeline_csv.c_str(), "w");
    if (csv_ == nullptr) throw std::runtime_error("cannot write " + options_.timeline_csv);
    std::fprintf(csv_,
                 "t_s,clearance_m,tcp_speed_m_s,joint_speed_rad_s,goal_index,mode,human_age_s,plans_refused,plan_min_clearance_m,"
                 "plan_terminated,tcp_person_m,speed_scale,separation_m,protective_separation_m\n");
  }
  const auto elapsed = [&] { return static_cast<double>(tools::wallClockUs() - t0_us_) * 1e-6; };
  const auto give_up_ready = elapsed() + options_.ready_timeout_s;
  while (!(status_ && status_->phase == status_t::PHASE_RUNNING) && elapsed() < give_up_ready && !stop) pump(0.05);
  if (!(status_ && status_->phase == status_t::PHASE_RUNNING)) s.failure = "cosmikd did not report PHASE_RUNNING";

  for (std::size_t i = 0; s.failure.empty() && i < goals.size() && !stop; ++i) {
    goal_index_ = static_cast<int>(i);
    const std::int64_t id = options_.first_goal_id + static_cast<std::int64_t>(i);
    const double t_sent = elapsed();
    double next_send = t_sent, next_progress = t_sent + 1.0;
    bool sent = false;
    if (options_.progress)
      std::printf("[%6.1f s] goal %zu/%zu (id %lld): TCP to (%.2f, %.2f, %.2f) m\n", t_sent, i + 1, goals.size(),
                  static_cast<long long>(id), goals[i].p_world_tcp_m.x(), goals[i].p_world_tcp_m.y(), goals[i].p_world_tcp_m.z());
    for (;;) {
      const bool acknowledged = status_ && status_->goal_id == id;
      if (!acknowledged && elapsed() >= next_send) {  // datagrams can be lost: repeat until acknowledged
        sendGoal(goals[i], id);
        if (!std::exchange(sent, true) && options_.on_goal_sent) options_.on_goal_sent(i);
        next_send = elapsed() + 0.5;
      }
      pump(0.02);
      resumeAfterContact(elapsed(), s);
      if (acknowledged && status_->goal_state == status_t::GOAL_REACHED) {
        ++s.goals_reached;
        s.goal_times_s.push_back(elapsed() - t_sent);
        if (options_.progress)
          std::printf("[%6.1f s] goal %zu reached in %.1f s (error %.1f mm), min clearance so far %.1f cm\n", elapsed(), i + 1,
                      elapsed() - t_sent, status_->goal_position_error_m * 1e3, min_clearance_m_ * 100.0);
        break;
      }
      if (acknowledged && status_->goal_state == status_t::GOAL_ABANDONED) {
        s.failure = "goal " + std::to_string(i + 1) + " abandoned by cosmikd (" + status_->fault_text + ")";
        break;
      }
      if (elapsed() - t_sent > options_.goal_timeout_s) {
        s.failure = "goal " + std::to_string(i + 1) + " not reached within " + std::to_string(options_.goal_timeout_s) + " s";
        break;
      }
      if (stop) break;
      if (options_.progress && elapsed() >= next_progress && status_) {
        next_progress += 1.0;
        std::printf("[%6.1f s]   %s, TCP %.0f mm from goal, clearance %.1f cm%s%s\n", elapsed(), modeName(status_->mode),
                    status_->goal_position_error_m * 1e3, min_clearance_m_ * 100.0,
                    (status_->fault_flags & status_t::FAULT_HUMAN_DATA_STALE) ? ", human data stale" : "",
                    status_->fault_text.empty() ? "" : (", " + status_->fault_text).c_str());
      }
    }
    std::fflush(stdout);
    if (s.failure.empty() && i + 1 < goals.size()) {
      const double until = elapsed() + options_.dwell_s;
      while (elapsed() < until && !stop) {
        pump(0.02);
        resumeAfterContact(elapsed(), s);
      }
    }
  }
  if (stop && s.failure.empty() && s.goals_reached < s.goals_total) s.failure = "interrupted";
  pump(0.1);
  s.min_clearance_cm = min_clearance_m_ * 100.0;
  s.collided = collided_;
  s.min_clearance_moving_cm = min_clearance_moving_m_ * 100.0;
  s.collided_while_moving = collided_moving_;
  s.plan_ms_p50 = percentile(plan_ms_, 0.5);
  s.plan_ms_p99 = percentile(plan_ms_, 0.99);
  if (status_) {
    s.missed_cycles = status_->missed_cycles;
    s.can_missed_replies = status_->can_missed_replies;
    s.contacts = status_->contacts;
    s.black_box_path = status_->black_box_path;
  }
  s.max_tcp_speed_near_person_m_s = max_tcp_speed_near_person_m_s_;
  s.max_tcp_speed_arm_near_person_m_s = max_tcp_speed_arm_near_person_m_s_;
  s.min_separation_m = min_separation_m_;
  s.protective_separation_at_min_m = protective_separation_at_min_m_;
  s.min_speed_scale = min_speed_scale_;
  s.faults = faults_;
  s.state_samples = states_;
  s.human_frames = human_frames_;
  s.duration_s = elapsed();
  if (csv_ != nullptr) std::fclose(csv_);
  csv_ = nullptr;
  return s;
}

}  // namespace cosmik::pick_place
