#include "tools/cli/goal_waiter.hpp"

#include <cstdio>

#include "tools/cli/status_view.hpp"

namespace cosmik::cli {

GoalOutcome GoalWaiter::onStatus(const status_t& status) {
  if (outcome_ != GoalOutcome::kPending) return outcome_;
  last_ = status;
  if (status.goal_id != goal_id_) return outcome_;
  if (status.goal_state == status_t::GOAL_REACHED) outcome_ = GoalOutcome::kReached;
  if (status.goal_state == status_t::GOAL_ABANDONED) outcome_ = GoalOutcome::kAbandoned;
  return outcome_;
}

std::string GoalWaiter::explanation() const {
  const std::string goal = "goal " + std::to_string(goal_id_);
  if (!last_) return goal + ": no status_t received";
  const status_t& s = *last_;
  char err[64];
  std::snprintf(err, sizeof(err), "%.3f m", s.goal_position_error_m);
  switch (outcome_) {
    case GoalOutcome::kReached:
      return goal + " reached (position error " + err + ")";
    case GoalOutcome::kAbandoned: {
      std::string why = s.fault_text.empty() ? s.last_rejection : s.fault_text;
      if (why.empty()) why = "mode " + modeName(s.mode);
      return goal + " abandoned: " + why;
    }
    case GoalOutcome::kPending:
      break;
  }
  if (s.goal_id != goal_id_)
    return goal + " not reached; the daemon reports goal " + std::to_string(s.goal_id) + " " +
           goalStateName(s.goal_state);
  return goal + " not reached; still " + goalStateName(s.goal_state) + ", position error " + err;
}

}  // namespace cosmik::cli
