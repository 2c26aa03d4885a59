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

#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/status_t.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/private_netns.hpp"

namespace cosmik::test {


struct StateRecord {
  double t_s = 0.0;  ///< receive time, steady clock. [s]
  std::int8_t mode = 0;
  std::vector<double> q_rad, v_rad_s;
  [[nodiscard]] double speed() const;  ///< joint speed norm. [rad/s]
};

/// Records robot_state_t, status_t and plan_t from cosmikd.
class DaemonObserver {
 public:
  DaemonObserver();
  ~DaemonObserver();

  [[nodiscard]] std::optional<status_t> status() const;
  [[nodiscard]] std::vector<StateRecord> states() const;
  [[nodiscard]] std::vector<double> planTimes() const;  ///< receive times of plan_t. [s]
  [[nodiscard]] std::int64_t statusCount() const;
  /// Waits until `pred(status)` holds (polling the newest status) or the timeout passes.
  bool waitForStatus(const std::function<bool(const status_t&)>& pred, std::chrono::milliseconds timeout) const;
  lcm::LCM& lcm() { return lcm_; }

  static double now();

 private:
  void onState(const lcm::ReceiveBuffer*, const std::string&);
  void onStatus(const lcm::ReceiveBuffer*, const std::string&);
  void onPlan(const lcm::ReceiveBuffer*, const std::string&);

  lcm::LCM lcm_;
  mutable std::mutex mutex_;
  std::optional<status_t> status_;
  std::int64_t statuses_ = 0;
  std::vector<StateRecord> states_;
  std::vector<double> plan_times_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct StackOptions {
  std::string human_script = "block-rest";   ///< empty: no cosmik-human
  std::vector<std::string> human_args;
  /// Text replacements applied to daemon/cosmikd_sim.yaml (each `from` must occur).
  std::vector<std::pair<std::string, std::string>> config_edits;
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
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] const std::string& config() const { return config_; }
  /// Logs of every process, for failure messages.
  [[nodiscard]] std::string logs() const;

 private:
  std::filesystem::path dir_;
  std::string config_;
  std::unique_ptr<ChildProcess> human_, daemon_, simarm_;
};

std::string binary(const char* name);

}  // namespace cosmik::test
