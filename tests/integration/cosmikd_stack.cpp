#include "tests/integration/cosmikd_stack.hpp"

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "lcmtypes/wire_check.hpp"
#include "tests/support/host_stall.hpp"
#include "tests/support/test_operator_key.hpp"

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

std::int64_t wallUs() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

goal_t poseGoal(std::int64_t id, double x, double y, double z) {
  goal_t g;
  g.utime = wallUs();
  g.goal_id = id;
  g.type = goal_t::TYPE_EE_POSE;
  g.frame_id = "world";
  g.p_frame_ee_m[0] = x;
  g.p_frame_ee_m[1] = y;
  g.p_frame_ee_m[2] = z;
  g.quat_frame_ee_wxyz[0] = 0.0;
  g.quat_frame_ee_wxyz[1] = 1.0;
  g.quat_frame_ee_wxyz[2] = 0.0;
  g.quat_frame_ee_wxyz[3] = 0.0;
  g.position_tolerance_m = 0.025;
  g.orientation_tolerance_rad = 0.15;
  g.n_joints = 0;
  g.joint_tolerance_rad = 0.0;
  return g;
}

bool sendGoal(DaemonObserver& obs, const goal_t& goal) {
  for (int i = 0; i < 20; ++i) {
    static_cast<void>(obs.publishSigned("COSMIK_GOAL", goal));
    if (obs.waitForStatus([&](const status_t& s) { return s.goal_id == goal.goal_id; }, std::chrono::milliseconds(250)))
      return true;
  }
  return false;
}

bool running(const DaemonObserver& obs) {
  return obs.waitForStatus([](const status_t& s) { return s.phase == +status_t::PHASE_RUNNING; }, std::chrono::seconds(20));
}

std::vector<StateRecord> since(const std::vector<StateRecord>& states, double t_s) {
  std::vector<StateRecord> out;
  for (const StateRecord& s : states)
    if (s.t_s >= t_s) out.push_back(s);
  return out;
}

bool waitForMotion(const DaemonObserver& obs, double speed_rad_s, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    const auto st = obs.states();
    if (!st.empty() && st.back().speed() > speed_rad_s) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

double StateRecord::maxJointSpeed() const {
  double m = 0.0;
  for (double v : v_rad_s) m = std::max(m, std::abs(v));
  return m;
}

double StateRecord::speed() const {
  double s = 0.0;
  for (double v : v_rad_s) s += v * v;
  return std::sqrt(s);
}

double DaemonObserver::now() { return StealRecorder::now(); }

DaemonObserver::DaemonObserver() : lcm_(kTestLcmUrl), signer_(testOperatorKey(), "test") {
  if (!lcm_.good()) throw std::runtime_error("LCM not available");
  lcm_.subscribe("COSMIK_ROBOT_STATE", &DaemonObserver::onState, this);
  lcm_.subscribe("COSMIK_STATUS", &DaemonObserver::onStatus, this);
  lcm_.subscribe("COSMIK_PLAN", &DaemonObserver::onPlan, this);
  lcm_.subscribe("COSMIK_HUMAN_CAPSULES", &DaemonObserver::onHuman, this);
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
  status_times_.push_back(now());
  status_flags_.push_back(m.fault_flags);
  status_missed_cycles_.push_back(m.missed_cycles);
}

void DaemonObserver::onPlan(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  plan_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  plan_times_.push_back(now());
}

void DaemonObserver::onHuman(const lcm::ReceiveBuffer* rbuf, const std::string&) {
  // A test's own 10 kHz flood comes back here too: decode at most every 10 ms.
  const double t = now();
  if (t - last_human_s_ < 0.01) return;
  last_human_s_ = t;
  human_capsules_t m;
  if (!lcmtypes::decodeChecked(rbuf->data, static_cast<int>(rbuf->data_size), m).ok) return;
  const double wall_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const std::lock_guard<std::mutex> lock(mutex_);
  human_arrivals_.push_back({t, m.utime, wall_s - static_cast<double>(m.utime) * 1e-6});
  human_ = std::move(m);
}

double DaemonObserver::latestHumanArrival(double from_s, double to_s, std::int64_t except_utime) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  double latest = 0.0;
  for (const HumanArrival& a : human_arrivals_)
    if (a.t_s >= from_s && a.t_s <= to_s && a.utime != except_utime) latest = std::max(latest, a.late_s);
  return latest;
}

std::optional<human_capsules_t> DaemonObserver::human() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return human_;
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

std::vector<double> DaemonObserver::statusTimes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return status_times_;
}

std::int32_t DaemonObserver::flagsBetween(double from_s, double to_s) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::int32_t flags = 0;
  for (std::size_t i = 0; i < status_times_.size(); ++i)
    if (status_times_[i] >= from_s && status_times_[i] <= to_s) flags |= status_flags_[i];
  return flags;
}

double DaemonObserver::firstFlagged(std::int32_t flags) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  for (std::size_t i = 0; i < status_times_.size(); ++i)
    if ((status_flags_[i] & flags) != 0) return status_times_[i];
  return -1.0;
}

std::int64_t DaemonObserver::largestMissedCyclesRise(double from_s, double to_s) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::int64_t rise = 0;
  for (std::size_t i = 1; i < status_times_.size(); ++i)
    if (status_times_[i] >= from_s && status_times_[i] <= to_s)
      rise = std::max(rise, status_missed_cycles_[i] - status_missed_cycles_[i - 1]);
  return rise;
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
    : dir_(fs::temp_directory_path() / ("cosmikd_stack_" + name + "_" + std::to_string(::getpid()))) {
  fs::create_directories(dir_);
  const std::string config_name = options.robot == "panda" ? "cosmikd_sim.yaml" : "cosmikd_" + options.robot + "_sim.yaml";
  std::string text = slurp(fs::path(COSMIK_SOURCE_DIR) / "daemon" / config_name);
  for (const auto& [from, to] : options.config_edits) {
    const auto pos = text.find(from);
    if (pos == std::string::npos) throw std::invalid_argument("config edit: '" + from + "' not in " + config_name);
    text.replace(pos, from.size(), to);
  }
  config_ = (dir_ / "cosmikd.yaml").string();
  std::ofstream(config_) << text;
  static_cast<void>(writeTestOperatorKey(dir_));
  // The daemon's robot entry is a name, so the copied file resolves it like the original.
  if (!options.human_script.empty()) startHuman(options.human_script, options.human_args);
  // A fresh simulated arm starts at its default pose: an earlier attempt's last known pose
  // (safety.plausibility.last_pose_file) is not its.
  std::error_code ignored;
  fs::remove(dir_ / "last_pose.yaml", ignored);
  // As in tools/demo: joint brakes hold the simulated arm until the daemon has enabled it.
  std::vector<std::string> simarm{binary("cosmik-simarm"), "--config", config_, "--bus", "loopback:cosmik-arm:1/2",
                                  "--fifo-priority", "90", "--cpus", "0", "--brakes", "--comm-timeout-ms",
                                  std::to_string(options.simarm_comm_timeout_ms),
                                  "--held-off-log", simarmHeldOffLog().string()};
  if (options.robot != "panda") {
    simarm.push_back("--robot");
    simarm.push_back((fs::path(COSMIK_SOURCE_DIR) / "planner" / "robots" / options.robot / (options.robot + ".yaml")).string());
  }
  simarm.insert(simarm.end(), options.simarm_args.begin(), options.simarm_args.end());
  simarm_ = std::make_unique<ChildProcess>(simarm, (dir_ / "simarm.log").string());
  daemon_ = std::make_unique<ChildProcess>(std::vector<std::string>{binary("cosmikd"), "--config", config_},
                                           (dir_ / "cosmikd.log").string());
}

void DaemonStack::startHuman(const std::string& script, const std::vector<std::string>& args) {
  std::vector<std::string> argv{binary("cosmik-human"), "--script", script};
  argv.insert(argv.end(), args.begin(), args.end());
  human_ = std::make_unique<ChildProcess>(argv, (dir_ / "human.log").string());
}

std::vector<HeldOff> DaemonStack::simarmHeldOffs() {
  const fs::path log = simarmHeldOffLog();
  std::error_code ignored;
  if (simarm_ && simarm_->running()) {
    fs::remove(log, ignored);
    ::kill(simarm_->pid(), SIGUSR2);
    for (int i = 0; i < 200 && !fs::exists(log, ignored); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return readHeldOffLog(log.string());
}

DaemonStack::~DaemonStack() {
  if (daemon_) daemon_->stop(SIGTERM, std::chrono::milliseconds(5000));
  if (simarm_) simarm_->stop(SIGTERM, std::chrono::milliseconds(2000));
  if (human_) human_->stop(SIGTERM, std::chrono::milliseconds(2000));
  // The logs are kept for a test that failed (or with COSMIK_KEEP_STACKS set, to compare
  // passing runs); otherwise a passing one leaves nothing behind in /tmp.
  std::error_code ignored;
  if (!::testing::Test::HasFailure() && std::getenv("COSMIK_KEEP_STACKS") == nullptr) fs::remove_all(dir_, ignored);
}

HostStall hostStallBehindTheFault(DaemonStack& stack, const DaemonObserver& obs, int missed_reply_limit, double since_s) {
  HostStall h;
  const double share = obs.steal().stealShareBetween(since_s, DaemonObserver::now());
  h.starved = share >= kStarvedShare;
  std::ostringstream out;
  out.precision(1);
  out << std::fixed << "the hypervisor took " << 100.0 * share << " % of the CPU time (steal) over the attempt";
  const std::int32_t faults = ~(+status_t::FAULT_PLANNER_HEARTBEAT | +status_t::FAULT_HUMAN_DATA_STALE);
  const std::optional<status_t> s = obs.status();
  if (!s || (s->fault_flags & faults) == 0) {
    h.stalled = h.starved;
    h.text = out.str();
    return h;
  }
  h.faulted = true;
  const double t_fault = obs.firstFlagged(faults);
  out << "; '" << s->fault_text << "': ";
  const double steal_ms = obs.steal().stealMsBetween(t_fault - 0.5, t_fault + 0.05);
  out << "the hypervisor took " << steal_ms << " ms of CPU time (steal) in the 0.5 s before; ";
  h.stalled = steal_ms >= HostStall::kStealMs;
  const std::int64_t skipped = obs.largestMissedCyclesRise(t_fault - 1.0, t_fault + 0.05);
  if (skipped >= HostStall::kStalledCycles) {
    h.stalled = true;
    out << "the torque loop skipped " << skipped << " cycles at once in the second before";
  }
  const bool missed = (s->fault_flags & status_t::FAULT_MISSED_REPLIES) != 0;
  const bool delayed = (s->fault_flags & (+status_t::FAULT_VELOCITY_LIMIT | +status_t::FAULT_TORQUE_LIMIT)) != 0;
  if (missed || delayed) {
    // Hold-offs that ended in the half second before the fault was seen (status_t comes every
    // 20 ms, so up to 50 ms after it): the longest, and their sum.
    double longest_ms = 0.0;
    double total_ms = 0.0;
    for (const HeldOff& held : stack.simarmHeldOffs()) {
      const double end_s = 1e-9 * static_cast<double>(held.from_ns) + 1e-6 * static_cast<double>(held.length_us);
      if (end_s < t_fault - 0.5 || end_s > t_fault + 0.05) continue;
      longest_ms = std::max(longest_ms, 1e-3 * static_cast<double>(held.length_us));
      total_ms += 1e-3 * static_cast<double>(held.length_us);
    }
    out << (skipped >= HostStall::kStalledCycles ? "; " : "") << "in the 0.5 s before, cosmik-simarm was held off the CPU for " << total_ms
        << " ms, at most " << longest_ms << " ms at once";
    if (missed && longest_ms >= missed_reply_limit - 2) {
      h.stalled = true;
      out << " (the limit is " << missed_reply_limit << " missed replies)";
    }
    // Answers that late reach the loop a cycle or more after their command: old feedback, which
    // the 2 ms reply-delay row shows ending in this fault; a real motor answers in microseconds.
    if (delayed && total_ms >= HostStall::kLateAnswersMs) {
      h.stalled = true;
      out << " (late answers are old feedback)";
    }
  } else if (!h.stalled) {
    out << "the torque loop skipped at most " << skipped << " cycles at once in the second before";
  }
  h.stalled = h.stalled || h.starved;
  h.text = out.str();
  return h;
}

std::string DaemonStack::logs() const {
  std::string s;
  for (const char* f : {"cosmikd.log", "simarm.log", "human.log"})
    s += std::string("---- ") + f + "\n" + slurp(dir_ / f);
  return s;
}

}  // namespace cosmik::test
