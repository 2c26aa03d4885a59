#include "tests/integration/cosmikd_stack.hpp"

#include <signal.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "lcmtypes/wire_check.hpp"

namespace cosmik::test {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string binary(const char* name) { return std::string(COSMIK_BIN_DIR) + "/" + name; }

double StateRecord::speed() const {
  double s = 0.0;
  for (double v : v_rad_s) s += v * v;
  return std::sqrt(s);
}

double DaemonObserver::now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

DaemonObserver::DaemonObserver() : lcm_(kTestLcmUrl) {
  if (!lcm_.good()) throw std::runtime_error("LCM not available");
  lcm_.subscribe("COSMIK_ROBOT_STATE", &DaemonObserver::onState, this);
  lcm_.subscribe("COSMIK_STATUS", &DaemonObserver::onStatus, this);
  lcm_.subscribe("COSMIK_PLAN", &DaemonObserver::onPlan, this);
  thread_ = std::thread([this] {
    while (!stop_.load()) lcm_.handleTimeout(10);
  });
}

DaemonObserver::~DaemonObserver() {
  stop_.store(true);
  thread_.join();
}

void DaemonObserver::onState(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  robot_state_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  states_.push_back({now(), m.mode, m.q_rad, m.v_rad_s});
}

void DaemonObserver::onStatus(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  status_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  status_ = m;
  ++statuses_;
}

void DaemonObserver::onPlan(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  plan_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  plan_times_.push_back(now());
}

std::optional<status_t> DaemonObserver::status() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

std::vector<StateRecord> DaemonObserver::states() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return states_;
}

std::vector<double> DaemonObserver::planTimes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return plan_times_;
}

std::int64_t DaemonObserver::statusCount() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return statuses_;
}

bool DaemonObserver::waitForStatus(const std::function<bool(const status_t&)>& pred, std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (const auto s = status(); s && pred(*s)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

DaemonStack::DaemonStack(const std::string& name, const StackOptions& options)
    : dir_(fs::temp_directory_path() / ("cosmikd_netns_test_" + name + "_" + std::to_string(::getpid()))) {
  fs::create_directories(dir_);
  std::string text = slurp(fs::path(COSMIK_SOURCE_DIR) / "daemon" / "cosmikd_sim.yaml");
  for (const auto& [from, to] : options.config_edits) {
    const auto pos = text.find(from);
    if (pos == std::string::npos) throw std::invalid_argument("config edit: '" + from + "' not in cosmikd_sim.yaml");
    text.replace(pos, from.size(), to);
  }
  config_ = (dir_ / "cosmikd.yaml").string();
  std::ofstream(config_) << text;
  // The daemon's robot entry is a name, so the copied file resolves it like the original.
  if (!options.human_script.empty()) startHuman(options.human_script, options.human_args);
  // As in tools/demo: joint brakes hold the simulated arm until the daemon has enabled it.
  simarm_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{binary("cosmik-simarm"), "--config", config_, "--bus", "loopback:cosmik-arm:1/2",
                               "--fifo-priority", "70", "--brakes"},
      (dir_ / "simarm.log").string());
  daemon_ = std::make_unique<ChildProcess>(std::vector<std::string>{binary("cosmikd"), "--config", config_},
                                           (dir_ / "cosmikd.log").string());
}

void DaemonStack::startHuman(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> argv{binary("cosmik-human"), "--script", script};
  argv.insert(argv.end(), args.begin(), args.end());
  human_ = std::make_unique<ChildProcess>(argv, (dir_ / "human.log").string());
}

DaemonStack::~DaemonStack() {
  if (daemon_) daemon_->stop(SIGTERM, std::chrono::milliseconds(5000));
  if (simarm_) simarm_->stop(SIGTERM, std::chrono::milliseconds(2000));
  if (human_) human_->stop(SIGTERM, std::chrono::milliseconds(2000));
}

std::string DaemonStack::logs() const {
  std::string s;
  for (const char* f : {"cosmikd.log", "simarm.log", "human.log"})
    s += std::string("---- ") + f + "\n" + slurp(dir_ / f);
  return s;
}

}  // namespace cosmik::test
