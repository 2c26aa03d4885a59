#pragma once
// One row of cosmikd's fault-injection matrix (DESIGN §5): the daemon, the simulated arm and a
// moving person as processes in a private network namespace, cosmik-pick-place driving the
// three-goal sequence around the person and measuring the true clearance, and the invariants
// every row asserts whatever its fault: the arm stays inside its joint limits, it never touches
// the person, and the daemon keeps publishing status_t while it runs.
#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "planner/model/robot_description.hpp"
#include "tests/integration/cosmikd_stack.hpp"

namespace cosmik::test {

/// What the invariants measured over a row.
struct RowMargins {
  double min_clearance_cm = 0.0;     ///< true robot-person clearance (pick-place); inf: no person seen
  double min_clearance_moving_cm = 0.0;  ///< the same while the arm moved
  double min_limit_margin_rad = 0.0; ///< smallest distance of any joint to its position limit
  int limit_joint = -1;              ///< the joint of that margin (0-based)
  double max_speed_fraction = 0.0;   ///< largest |v| / v_max over joints and samples
  double max_status_gap_s = 0.0;     ///< longest silence between two status_t while the daemon ran
};

/// How one attempt of a row ended, as the row's body fills it in for the retry loop.
struct Attempt {
  int number = 1;          ///< 1 up to FaultRow::kAttempts
  nlohmann::json summary;  ///< cosmik-pick-place's, when the attempt waited for it
  /// The row's own sign that the attempt is spoilt, which a starved host may explain.
  bool spoilt = false;
  /// Judged as it is, with no question about the host: what happened is the injected fault's.
  bool stands = false;
  /// What else spoilt it, if anything: the attempt is repeated below kAttempts, saying so.
  std::string repeat_because;
};

class FaultRow : public ::testing::Test {
 public:
  /// missed_reply_limit of systemd/cosmikd.yaml, which daemon/cosmikd_sim.yaml keeps.
  static constexpr int kMissedReplyLimit = 5;
  /// Attempts of a row whose earlier attempts a host stall spoilt (attemptUntilItStands).
  static constexpr int kAttempts = 4;
  /// cosmik-pick-place's --goal-timeout-s for each of the three goals.
  static constexpr int kGoalTimeout_s = 40;
  /// How long a row waits for the three goals: each may take its whole timeout (the arm waits
  /// out whole cycles of the person's motion when the forearm blocks its path).
  static constexpr std::chrono::seconds kThreeGoals{3 * kGoalTimeout_s + 10};
  /// A config edit appending `yaml` (top-level keys) to the simulated config.
  static std::pair<std::string, std::string> appendConfig(const std::string& yaml);

 protected:
  FaultRow();
  ~FaultRow() override;

  /// Starts the stack and cosmik-pick-place, waits for the daemon to run and the arm to move
  /// faster than `speed_rad_s`. When either does not happen it fails the test and throws, so
  /// that the row ends there (gtest reports the exception) and the fixture stops the stack: a
  /// fatal assertion here would return to a caller that goes on with no stack.
  void startMoving(const std::string& name, const StackOptions& options, double speed_rad_s = 0.3);
  /// Stops pick-and-place and the stack (for a row that repeats an attempt).
  void tearDownStack();
  /// Signals cosmik-simarm to begin the faults given with --faults-on-sigusr1; returns the time.
  double armSimFaults();
  /// Waits up to `timeout` for cosmik-pick-place to end (else stops it) and returns its summary.
  nlohmann::json pickPlaceSummary(std::chrono::seconds timeout);
  /// For rows whose reaction stops the arm: the scripted person does not avoid it, so contact
  /// with the arm at rest is reported rather than failed (contact while it moves always fails).
  void allowContactWithTheArmAtRest() { contact_at_rest_allowed_ = true; }
  /// For a row whose fault makes the measured velocity run past its rating before the margin
  /// trips the fault: the overshoot is reported rather than failed (positions stay bounded).
  void allowVelocityOvershoot() { velocity_overshoot_allowed_ = true; }
  /// Asserts the invariants over everything recorded so far (status gaps up to `daemon_end_s`,
  /// default now) and prints one line for the matrix: the row, its `reaction`, the margins.
  RowMargins expectInvariants(const nlohmann::json& summary, const std::string& reaction, double daemon_end_s = -1.0);

  /// The retry loop of every row that repeats: runs `attempt` (which starts the stack with
  /// startMoving, injects the row's fault and fills in how the attempt ended) until an attempt
  /// stands, and returns that one for the row to judge. An attempt that does not stand is
  /// repeated, up to kAttempts in all, when a host stall spoilt it (repeatAfterAHostStall) or it
  /// gives a reason of its own. A fatal assertion in `attempt` ends the row (it throws, as
  /// startMoving does).
  Attempt attemptUntilItStands(const std::function<void(Attempt&)>& attempt);

  /// Polls the newest status_t until `pred` holds; returns when it was seen (< 0: not within `timeout`).
  double timeWhen(const std::function<bool(const status_t&)>& pred, std::chrono::milliseconds timeout);

  [[nodiscard]] DaemonStack& stack() { return *stack_; }
  [[nodiscard]] DaemonObserver& obs() { return *obs_; }
  [[nodiscard]] const model::RobotDescription& robot() const { return robot_; }
  [[nodiscard]] std::string logs() const;
  /// cosmik-pick-place's timeline.csv from 1.5 s before its least clearance to 0.3 s after,
  /// every 50 ms: what the arm did (mode, TCP speed) as the person came closest.
  [[nodiscard]] std::string timelineAtLeastClearance() const;

 private:
  /// Fails the test with `why` and the logs, then throws (see startMoving).
  [[noreturn]] void abortRow(const std::string& why);
  /// For an attempt that ended in a fault its own fault does not explain, or on a starved host:
  /// when the host stalled the simulated arm or the torque loop just before the fault, or took
  /// a large share of the CPU over the attempt (hostStallBehindTheFault), prints the evidence,
  /// tears the attempt down and returns true (below kAttempts) for the caller to repeat it.
  /// A starved attempt without a fault is repeated only when `summary` (cosmik-pick-place's, if
  /// given) shows it spoilt: fewer than three goals, or contact while moving, or `spoilt`.
  /// Otherwise prints why not (after a fault) and returns false: the attempt is judged as it is.
  bool repeatAfterAHostStall(int attempt, const nlohmann::json& summary, bool spoilt);

  model::RobotDescription robot_;
  std::unique_ptr<DaemonStack> stack_;
  std::unique_ptr<DaemonObserver> obs_;
  std::unique_ptr<ChildProcess> pick_place_;
  std::string name_;
  double t_start_ = 0.0;
  bool contact_at_rest_allowed_ = false;
  bool velocity_overshoot_allowed_ = false;
};

}  // namespace cosmik::test
