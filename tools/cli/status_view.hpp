#pragma once
// What `cosmik-cli status` shows: the newest status_t, robot_state_t and plan_t, as a compact
// block (refreshed in place) or as one line.
#include <optional>
#include <string>

#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/status_t.hpp"

namespace cosmik::cli {

class StatusView {
 public:
  void onStatus(const status_t& s) { status_ = s; }
  void onRobotState(const robot_state_t& s) { robot_state_ = s; }
  void onPlan(const plan_t& p) { plan_ = p; }

  [[nodiscard]] bool hasStatus() const { return status_.has_value(); }
  /// Multi-line block, every line "label  values". Before the first status_t: a waiting line.
  [[nodiscard]] std::string block() const;
  /// One line: phase, mode, goal, clearance, latencies, rejections, fault.
  [[nodiscard]] std::string line() const;

 private:
  std::optional<status_t> status_;
  std::optional<robot_state_t> robot_state_;
  std::optional<plan_t> plan_;
};

[[nodiscard]] std::string modeName(int mode);
[[nodiscard]] std::string phaseName(int phase);
[[nodiscard]] std::string goalStateName(int goal_state);
/// "BUS_OFF|MOTOR" for the set FAULT_* bits, "none" for 0.
[[nodiscard]] std::string faultFlagNames(int fault_flags);

}  // namespace cosmik::cli
