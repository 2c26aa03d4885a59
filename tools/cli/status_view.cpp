#include "tools/cli/status_view.hpp"

#include <cinttypes>
#include <cstdio>

namespace cosmik::cli {
namespace {

std::string format(const char* fmt, auto... args) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), fmt, args...);
  return buf;
}

/// An age in seconds, "-" when never received.
std::string age(double s) { return s < 0.0 ? "-" : format("%.2fs", s); }

std::string quoted(const std::string& s) { return s.empty() ? "-" : "\"" + s + "\""; }

std::string goalText(const status_t& s) {
  if (s.goal_state == status_t::GOAL_NONE) return "none";
  std::string t = format("%" PRId64 " %s", s.goal_id, goalStateName(s.goal_state).c_str());
  if (s.goal_position_error_m >= 0.0) t += format(" err %.3fm", s.goal_position_error_m);
  if (s.goal_orientation_error_rad >= 0.0) t += format("/%.3frad", s.goal_orientation_error_rad);
  return t;
}

std::int64_t rejections(const status_t& s) {
  return s.rejected_human_capsules + s.rejected_human_keypoints + s.rejected_scenes + s.rejected_goals +
         s.rejected_commands + s.rejected_plans;
}

}  // namespace

std::string modeName(int mode) {
  switch (mode) {
    case robot_state_t::MODE_HOLD: return "HOLD";
    case robot_state_t::MODE_TRACKING: return "TRACKING";
    case robot_state_t::MODE_STOPPING: return "STOPPING";
    case robot_state_t::MODE_FAULT: return "FAULT";
    case robot_state_t::MODE_DISABLED: return "DISABLED";
    default: return "MODE?" + std::to_string(mode);
  }
}

std::string phaseName(int phase) {
  switch (phase) {
    case status_t::PHASE_STARTING: return "STARTING";
    case status_t::PHASE_RUNNING: return "RUNNING";
    case status_t::PHASE_SHUTTING_DOWN: return "SHUTTING_DOWN";
    default: return "PHASE?" + std::to_string(phase);
  }
}

std::string goalStateName(int goal_state) {
  switch (goal_state) {
    case status_t::GOAL_NONE: return "NONE";
    case status_t::GOAL_ACTIVE: return "ACTIVE";
    case status_t::GOAL_REACHED: return "REACHED";
    case status_t::GOAL_ABANDONED: return "ABANDONED";
    default: return "GOAL?" + std::to_string(goal_state);
  }
}

std::string faultFlagNames(int fault_flags) {
  struct Flag {
    int bit;
    const char* name;
  };
  static const Flag kFlags[] = {
      {status_t::FAULT_MISSED_REPLIES, "MISSED_REPLIES"}, {status_t::FAULT_BUS_OFF, "BUS_OFF"},
      {status_t::FAULT_MOTOR, "MOTOR"},                   {status_t::FAULT_NONFINITE_FEEDBACK, "NONFINITE_FEEDBACK"},
      {status_t::FAULT_EXCHANGE_FAILED, "EXCHANGE_FAILED"}, {status_t::FAULT_POSITION_LIMIT, "POSITION_LIMIT"},
      {status_t::FAULT_VELOCITY_LIMIT, "VELOCITY_LIMIT"}, {status_t::FAULT_TORQUE_LIMIT, "TORQUE_LIMIT"},
      {status_t::FAULT_NONFINITE_COMMAND, "NONFINITE_COMMAND"}, {status_t::FAULT_PLANNER_HEARTBEAT, "PLANNER_HEARTBEAT"},
      {status_t::FAULT_HUMAN_DATA_STALE, "HUMAN_DATA_STALE"}, {status_t::FAULT_SECOND_MASTER, "SECOND_MASTER"},
      {status_t::FAULT_ENCODER_JUMP, "ENCODER_JUMP"},         {status_t::FAULT_ENCODER_FROZEN, "ENCODER_FROZEN"},
      {status_t::FAULT_START_POSE, "START_POSE"},             {status_t::FAULT_CONTACT, "CONTACT"}};
  std::string names;
  int known = 0;
  for (const Flag& f : kFlags) {
    known |= f.bit;
    if ((fault_flags & f.bit) == 0) continue;
    if (!names.empty()) names += '|';
    names += f.name;
  }
  if ((fault_flags & ~known) != 0) {
    if (!names.empty()) names += '|';
    names += format("0x%x", fault_flags & ~known);
  }
  return names.empty() ? "none" : names;
}

std::string StatusView::block() const {
  if (!status_) return "waiting for status_t on COSMIK_STATUS ...\n";
  const status_t& s = *status_;
  std::string b;
  b += format("cosmikd  phase %s  mode %s  status #%" PRId64 "\n", phaseName(s.phase).c_str(), modeName(s.mode).c_str(),
              s.sequence);
  b += format("goal     %s  reached %" PRId64 "\n", goalText(s).c_str(), s.goals_reached);
  if (plan_) {
    const plan_t& p = *plan_;
    b += format("plan     #%" PRId64 " %s K=%d  clearance %.3fm  survival %.2f  compute %.1fms\n", p.sequence,
                p.scoring == plan_t::SCORING_CAT ? "CaT" : "vanilla", p.n_rollouts, p.min_clearance_m,
                p.survival_mean, p.compute_time_s * 1e3);
  } else {
    b += "plan     - (no plan_t on COSMIK_PLAN)\n";
  }
  b += format("loop     %.2fms period  latency p50 %.0fus p99 %.0fus max %.0fus  missed %" PRId64 "\n",
              s.loop_period_s * 1e3, s.loop_latency_p50_s * 1e6, s.loop_latency_p99_s * 1e6, s.loop_latency_max_s * 1e6,
              s.missed_cycles);
  b += format("planner  p50 %.1fms p99 %.1fms max %.1fms\n", s.plan_time_p50_s * 1e3, s.plan_time_p99_s * 1e3,
              s.plan_time_max_s * 1e3);
  b += format("inputs   age human %s scene %s goal %s plan %s state %s\n", age(s.human_capsules_age_s).c_str(),
              age(s.scene_age_s).c_str(), age(s.goal_age_s).c_str(), age(s.plan_age_s).c_str(),
              age(s.robot_state_age_s).c_str());
  b += format("rejected capsules %" PRId64 " keypoints %" PRId64 " scenes %" PRId64 " goals %" PRId64
              " commands %" PRId64 " plans %" PRId64 "  last %s\n",
              s.rejected_human_capsules, s.rejected_human_keypoints, s.rejected_scenes, s.rejected_goals,
              s.rejected_commands, s.rejected_plans, quoted(s.last_rejection).c_str());
  b += format("guard    brakes %" PRId64 "  both touching %" PRId64 " (plan kept %" PRId64 ")  predicted capsules %d\n",
              s.contact_brakes, s.contact_both_touch, s.contact_brakes_worse, s.human_capsules_predicted);
  b += format("safety   separation %s (S_p %.1f cm)  speed scale %.2f (slowed %" PRId64 " cycles)  contacts %" PRId64,
              s.separation_m < 0 ? "-" : format("%.1f cm", s.separation_m * 100.0).c_str(), s.protective_separation_m * 100.0,
              s.speed_scale, s.speed_scaled_cycles, s.contacts);
  if (s.contact_joint >= 0) b += format(" (joint %d, %.1f N m)", s.contact_joint + 1, s.contact_torque_Nm);
  if (!s.black_box_path.empty()) b += format("  black box %s", s.black_box_path.c_str());
  b += "\n";
  // "missed replies N" ends the line: tests/hil/guest-init reads it there.
  b += format("can      errors %" PRId64 "  unexpected frames %" PRId64, s.can_errors, s.can_unexpected_frames);
  if (s.can_last_unexpected_id >= 0) b += format(" (last id 0x%" PRIX64 ")", s.can_last_unexpected_id);
  b += format("  missed replies %" PRId64 "\n", s.can_missed_replies);
  b += format("fault    %s", faultFlagNames(s.fault_flags).c_str());
  if (s.fault_joint >= 0) b += format("  joint %d", s.fault_joint);
  b += "  " + quoted(s.fault_text) + "\n";
  if (robot_state_) {
    b += format("robot    #%" PRId64 " %s  q", robot_state_->sequence, modeName(robot_state_->mode).c_str());
    for (double q : robot_state_->q_rad) b += format(" %+.3f", q);
    b += " rad\n";
  }
  return b;
}

std::string StatusView::line() const {
  if (!status_) return "waiting for status_t on COSMIK_STATUS ...";
  const status_t& s = *status_;
  std::string l = format("%s %s goal %s", phaseName(s.phase).c_str(), modeName(s.mode).c_str(), goalText(s).c_str());
  if (plan_) l += format(" | clear %.3fm", plan_->min_clearance_m);
  l += format(" | loop p99 %.0fus plan p99 %.1fms | human %s | rejected %" PRId64, s.loop_latency_p99_s * 1e6,
              s.plan_time_p99_s * 1e3, age(s.human_capsules_age_s).c_str(), rejections(s));
  if (s.fault_flags != 0 || !s.fault_text.empty())
    l += " | FAULT " + faultFlagNames(s.fault_flags) + " " + quoted(s.fault_text);
  return l;
}

}  // namespace cosmik::cli
