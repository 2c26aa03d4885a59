#pragma once
// `cosmik-cli wait-goal ID`: decides from status_t messages whether goal ID was reached.
#include <cstdint>
#include <optional>
#include <string>

#include "cosmik/status_t.hpp"

namespace cosmik::cli {

enum class GoalOutcome { kPending, kReached, kAbandoned };

class GoalWaiter {
 public:
  explicit GoalWaiter(std::int64_t goal_id) : goal_id_(goal_id) {}

  /// kReached / kAbandoned once status_t reports that state for this goal id; kPending otherwise
  /// (another goal, or this one still active). The outcome is final once decided.
  GoalOutcome onStatus(const status_t& status);

  [[nodiscard]] GoalOutcome outcome() const { return outcome_; }
  /// Why the wait ended, or (pending) what the last status said; for the user.
  [[nodiscard]] std::string explanation() const;

 private:
  std::int64_t goal_id_;
  GoalOutcome outcome_ = GoalOutcome::kPending;
  std::optional<status_t> last_;
};

}  // namespace cosmik::cli
