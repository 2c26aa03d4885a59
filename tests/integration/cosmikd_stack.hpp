#pragma once
// cosmikd, cosmik-simarm and cosmik-human as child processes on the loopback CAN bus and LCM,
// plus an LCM observer in the test process that records what the daemon publishes. Meant to run
// inside a private network namespace (see cosmikd_netns_test.cpp).
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "cosmik/goal_t.hpp"
#include "lcmtypes/operator_mac.hpp"
#include "cosmik/human_capsules_t.hpp"
#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/status_t.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/held_off_log.hpp"
#include "tests/support/private_netns.hpp"
#include "tests/support/steal_recorder.hpp"

namespace cosmik::test {


struct StateRecord {
  double t_s = 0.0;  ///< receive time, steady clock. [s]
  std::int8_t mode = 0;
  std::vector<double> q_rad, v_rad_s;
  [[nodiscard]] double speed() const;  ///< joint speed norm. [rad/s]
  [[nodiscard]] double maxJointSpeed() const;  ///< largest |v| of one joint (the loop's rest test). [rad/s]
};

/// Records robot_state_t, status_t and plan_t from cosmikd.
class DaemonObserver {
 public:
  DaemonObserver();
  ~DaemonObserver();

  [[nodiscard]] std::optional<status_t> status() const;
  [[nodiscard]] std::vector<StateRecord> states() const;
  [[nodiscard]] std::vector<double> planTimes() const;  ///< receive times of plan_t. [s]
  [[nodiscard]] std::vector<double> statusTimes() const;  ///< receive times of status_t. [s]
  /// OR of status_t.fault_flags over the messages received in [from_s, to_s].
  [[nodiscard]] std::int32_t flagsBetween(double from_s, double to_s) const;
  /// Receive time of the first status_t whose fault_flags has any bit of `flags` (< 0: none). [s]
  [[nodiscard]] double firstFlagged(std::int32_t flags) const;
  /// The largest rise of status_t.missed_cycles (torque-loop deadlines skipped) from one status_t
  /// to the next among those received in [from_s, to_s].
  [[nodiscard]] std::int64_t largestMissedCyclesRise(double from_s, double to_s) const;
  [[nodiscard]] std::int64_t statusCount() const;
  /// The newest human_capsules_t on COSMIK_HUMAN_CAPSULES (the estimator's, or a test's).
  [[nodiscard]] std::optional<human_capsules_t> human() const;
  /// How late the human frames received in [from_s, to_s] came, the latest of them: wall clock
  /// at arrival minus their utime, leaving out frames stamped `except_utime` (a test's repeats).
  /// When the simulated estimator itself falls behind, the daemon is right to call its data
  /// stale. [s]; 0 with no such frame.
  [[nodiscard]] double latestHumanArrival(double from_s, double to_s, std::int64_t except_utime) const;
  /// Waits until `pred(status)` holds (polling the newest status) or the timeout passes.
  bool waitForStatus(const std::function<bool(const status_t&)>& pred, std::chrono::milliseconds timeout) const;
  lcm::LCM& lcm() { return lcm_; }
  /// Signs `msg` with the test operator key (client "test") and publishes it on `channel`;
  /// returns the bytes sent (a test may send them again: a replay).
  template <class Msg>
  std::vector<std::uint8_t> publishSigned(const std::string& channel, Msg msg) {
    const std::vector<std::uint8_t> bytes = signer_.sign(msg, channel);
    lcm_.publish(channel, bytes.data(), static_cast<unsigned>(bytes.size()));
    return bytes;
  }
  /// The hypervisor's steal time while this observer lived.
  [[nodiscard]] const StealRecorder& steal() const { return steal_; }

  static double now();

 private:
  void onState(const lcm::ReceiveBuffer*, const std::string&);
  void onStatus(const lcm::ReceiveBuffer*, const std::string&);
  void onPlan(const lcm::ReceiveBuffer*, const std::string&);
  void onHuman(const lcm::ReceiveBuffer*, const std::string&);

  lcm::LCM lcm_;
  lcmtypes::OperatorSigner signer_;
  mutable std::mutex mutex_;
  std::optional<status_t> status_;
  std::int64_t statuses_ = 0;
  std::vector<StateRecord> states_;
  std::vector<double> plan_times_;
  std::vector<double> status_times_;
  std::vector<std::int32_t> status_flags_;
  std::vector<std::int64_t> status_missed_cycles_;
  std::optional<human_capsules_t> human_;
  double last_human_s_ = 0.0;  ///< observer thread only
  struct HumanArrival {
    double t_s;                ///< receive time (now())
    std::int64_t utime;        ///< the frame's
    double late_s;             ///< wall clock at arrival minus utime
  };
  std::vector<HumanArrival> human_arrivals_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  StealRecorder steal_;
};

struct StackOptions {
  /// The simulated arm: daemon/cosmikd_sim.yaml (the default robot), or for another robot NAME
  /// daemon/cosmikd_NAME_sim.yaml, cosmik-simarm on planner/robots/NAME.
  std::string robot = "panda";
  std::string human_script = "block-rest";   ///< empty: no cosmik-human
  std::vector<std::string> human_args;
  /// Text replacements applied to the robot's config (each `from` must occur). The copy
  /// sits beside the test operator key (tests/support/test_operator_key.hpp).
  std::vector<std::pair<std::string, std::string>> config_edits;
  std::vector<std::string> simarm_args;     ///< added to cosmik-simarm's command line
  /// The simulated motors' communication timeout. Longer than a real motor's (20-50 ms): this
  /// shared machine holds processes off the CPU for 50 ms and more now and then, which would
  /// time the motors out (and fault the daemon) in rows about other faults.
  int simarm_comm_timeout_ms = 200;
};

/// The three processes, started in the order the demo uses.
class DaemonStack {
 public:
  DaemonStack(const std::string& name, const StackOptions& options);
  ~DaemonStack();

  test::ChildProcess& daemon() { return *daemon_; }
  test::ChildProcess* human() { return human_.get(); }
  test::ChildProcess& simarm() { return *simarm_; }
  void startHuman(const std::string& script, const std::vector<std::string>& args);
  /// The processes' config and logs; removed with the stack unless the test has failed.
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] const std::string& config() const { return config_; }
  /// The test operator key beside the config (operator.key_file).
  [[nodiscard]] std::string keyFile() const { return (dir_ / "operator.key").string(); }
  /// When cosmik-simarm was held off the CPU (its --held-off-log; CLOCK_MONOTONIC, the clock of
  /// DaemonObserver::now()). A running simarm writes it on request (SIGUSR2) and goes on, so the
  /// row can still watch the motors; an empty list when it did not answer within 1 s.
  [[nodiscard]] std::vector<HeldOff> simarmHeldOffs();
  /// Logs of every process, for failure messages.
  [[nodiscard]] std::string logs() const;

 private:
  [[nodiscard]] std::filesystem::path simarmHeldOffLog() const { return dir_ / "simarm_held_off.log"; }

  std::filesystem::path dir_;
  std::string config_;
  std::unique_ptr<ChildProcess> human_, daemon_, simarm_;
};

/// What the host did behind the fault the daemon reports, if anything. On a shared machine the
/// hypervisor holds the whole VM off the CPU now and then (steal time; 10-300 ms seen), which a
/// robot PC never does, and a fault that follows is the host's doing:
///  - kStealMs of steal time or more in the 0.5 s before any fault;
///  - with or without a fault, steal of kStarvedShare of the CPU time or more since `since_s`
///    (the start of the attempt; tests/support/host_stall.hpp);
///  - cosmik-simarm held off for missed_reply_limit - 2 ms or more in the 0.5 s before a
///    missed-replies fault: its motors fell silent while the torque loop ran on;
///  - cosmik-simarm held off for kLateAnswersMs in all in the 0.5 s before a velocity or torque
///    limit fault: its late answers are feedback a cycle or more old, which makes a host-side PD
///    oscillate (the 2 ms reply-delay row's reaction);
///  - the torque loop skipping kStalledCycles cycles or more between two status_t in the second
///    before any fault: it sent nothing, and the simulated motors kept the last torque meanwhile.
struct HostStall {
  static constexpr std::int64_t kStalledCycles = 20;
  static constexpr double kLateAnswersMs = 10.0;
  static constexpr double kStealMs = 20.0;
  /// An attempt starts after a second under this share of steal (waitForAQuietHost).
  static constexpr double kQuietShare = 0.02;
  bool faulted = false;  ///< the newest status_t reports a fault (planner heartbeat, stale person aside)
  bool starved = false;  ///< the hypervisor took kStarvedShare of the CPU time or more
  bool stalled = false;  ///< the host is behind it
  std::string text;      ///< the fault and what was found
};
/// Reads cosmik-simarm's held-off log, so stops it first when a fault is reported.
HostStall hostStallBehindTheFault(DaemonStack& stack, const DaemonObserver& obs, int missed_reply_limit, double since_s);

std::string binary(const char* name);

/// Wall clock, as LCM utime. [us]
std::int64_t wallUs();
/// A TCP pose goal pointing down at (x, y, z) in the world frame, 2.5 cm / 0.15 rad tolerances.
goal_t poseGoal(std::int64_t id, double x, double y, double z);
/// Publishes `goal`, signed anew each time, until the daemon's status acknowledges it.
bool sendGoal(DaemonObserver& obs, const goal_t& goal);
/// Waits (20 s) for the daemon to report PHASE_RUNNING.
bool running(const DaemonObserver& obs);
/// Every state recorded at or after t_s.
std::vector<StateRecord> since(const std::vector<StateRecord>& states, double t_s);
/// Waits (up to `timeout`) until the newest recorded joint speed exceeds `speed_rad_s`.
bool waitForMotion(const DaemonObserver& obs, double speed_rad_s, std::chrono::milliseconds timeout);

/// Encoded bytes of an LCM message.
template <class Msg>
std::vector<std::uint8_t> encoded(const Msg& msg) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

}  // namespace cosmik::test
