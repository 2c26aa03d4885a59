// Two processes over the UDP loopback CAN fallback: this process runs the torque loop
// (runTorqueLoop on a 1 kHz PeriodicLoop, SCHED_FIFO when permitted, memory locked) with
// ArmDriver on node 0; cosmik-simarm, a child process, runs the MuJoCo arm behind the motors'
// protocol on node 1, with the shipped motor config (drivers/arm/panda_sim_arm.yaml: seven motors
// on one CAN FD bus). A scripted planner thread publishes 1 s plans at 50 Hz with a heartbeat, as
// the MPPI thread would.
//
// One nominal row (hold the ready pose, then a joint-space move and back; no reply missed or late
// except while a process was measurably held off the CPU, none at all under
// COSMIK_STRICT_TIMING=1) and one row per injected fault, each asserting its reaction (DESIGN §5). Silence is judged
// in one place: the driver reports missed replies (fresh, consecutive_missed) and flags a fault
// only when a motor reports one (error code, or disabled while it should be enabled); the loop
// faults with kMissedReplies, naming the lowest silent joint, once a motor has missed
// TorqueLoopConfig::missed_reply_limit replies in a row. So a lossy bus, a dead motor and a
// traffic stop over loopback (which carries no bus-off error frames) all end in kMissedReplies.
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <span>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "daemon/torque_loop/run_torque_loop.hpp"
#include "daemon/torque_loop/torque_loop.hpp"
#include "drivers/arm/arm_driver.hpp"
#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/arm/make_bus.hpp"
#include "drivers/can/loopback_bus.hpp"
#include "drivers/sim/mujoco_arm.hpp"  // PlantConfig only: the plant constants cosmik-simarm runs with
#include "planner/control/plan.hpp"
#include "planner/control/plan_follower.hpp"
#include "planner/model/dynamics.hpp"
#include "planner/model/robot_description.hpp"
#include "rt/monotonic_clock.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/thread_setup.hpp"
#include "rt/triple_buffer.hpp"
#include "tests/support/child_process.hpp"
#include "tests/support/held_off_log.hpp"
#include "tests/support/host_stall.hpp"
#include "tests/support/steal_recorder.hpp"

namespace cosmik::daemon {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr int kDof = 7;
constexpr std::int64_t kPeriodNs = 1'000'000;
constexpr double kPlanStage_s = 0.02;  ///< stage length of the scripted planner's plans. [s]
constexpr int kTorqueFifoPriority = 80;
// The "motors" share the torque thread's CPU at a higher priority, as in daemon/cosmikd_sim.yaml:
// they answer each command at once, and a stall of that CPU holds off both together.
constexpr int kSimArmFifoPriority = 90;
constexpr int kTorqueCpu = 0;
constexpr int kPlannerFifoPriority = 20;  // planner threads run below the torque thread (DESIGN §4)

std::string sourcePath(const std::string& rel) { return std::string(COSMIK_SOURCE_DIR) + "/" + rel; }
/// The shipped motors (one CAN FD bus); COSMIK_IT_ARM_YAML selects another arm config.
std::string simArmYaml() {
  const char* env = std::getenv("COSMIK_IT_ARM_YAML");
  return env != nullptr ? std::string(env) : sourcePath("drivers/arm/panda_sim_arm.yaml");
}
std::string pandaYaml() { return sourcePath("planner/robots/panda/panda.yaml"); }
/// The Panda's own gains (its YAML's `follower_gains`).
const control::FollowerGains& pandaGains() {
  static const control::FollowerGains gains = control::followerGains(model::loadRobotDescription(pandaYaml()));
  return gains;
}

Eigen::VectorXd qReady() {
  Eigen::VectorXd q(kDof);
  q << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4;
  return q;
}

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

// ---- the loopback bus ---------------------------------------------------------------------------

bool udpPortFree(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof(a)) == 0;
  ::close(fd);
  return ok;
}

/// A loopback bus name of this process whose two ports (node 0 and 1) are free right now. Names
/// hash onto 512 port slots, so another test's bus may share a slot: try names until one is free.
std::string freeBusName(const std::string& row) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    const std::string name = "cosmik-it-" + row + "-" + std::to_string(::getpid()) + "-" + std::to_string(attempt);
    const std::uint16_t base = can::loopbackBasePort(name);
    if (udpPortFree(base) && udpPortFree(static_cast<std::uint16_t>(base + 1))) return name;
  }
  throw std::runtime_error("no free loopback port pair");
}

// ---- what the loop exchanged --------------------------------------------------------------------

/// The driver's view of one exchange, kept for the assertions.
struct ExchangeRecord {
  bool ok = false;
  bool bus_off = false;
  std::array<bool, arm::kMaxJoints> fresh{};
  std::array<bool, arm::kMaxJoints> fault{};
  std::array<std::uint32_t, arm::kMaxJoints> consecutive_missed{};
  /// Time left until the reply deadline when the last command of the exchange had been sent
  /// (negative: sent too late for any reply to count). [ns]
  std::int64_t slack_ns = 0;
};

/// A CanBus that forwards to another and keeps the time of its last send, to tell when the
/// torque thread's commands actually left (the thread can be held off the CPU while sending).
class SendTimingBus final : public can::CanBus {
 public:
  explicit SendTimingBus(std::unique_ptr<can::CanBus> bus) : bus_(std::move(bus)) {}
  [[nodiscard]] bool send(const can::CanFrame& frame) override {
    const bool ok = bus_->send(frame);
    last_send_ = Clock::now();
    return ok;
  }
  [[nodiscard]] int sendBurst(std::span<const can::CanFrame> frames, std::span<bool> accepted) override {
    const int n = bus_->sendBurst(frames, accepted);
    last_send_ = Clock::now();
    return n;
  }
  [[nodiscard]] int receive(can::CanFrame* out, int max, Clock::time_point deadline) override {
    return bus_->receive(out, max, deadline);
  }
  [[nodiscard]] int takeErrorEvents(can::CanErrorEvent* out, int max) override { return bus_->takeErrorEvents(out, max); }
  [[nodiscard]] can::BusStats stats() const override { return bus_->stats(); }
  [[nodiscard]] std::string_view name() const override { return bus_->name(); }
  /// Torque thread (the one that sends).
  [[nodiscard]] Clock::time_point lastSend() const { return last_send_; }

 private:
  std::unique_ptr<can::CanBus> bus_;
  Clock::time_point last_send_{};
};

/// ArmIo that forwards to the ArmDriver and records every exchange into preallocated storage
/// (no allocation in the torque thread).
class RecordingArmIo final : public arm::ArmIo {
 public:
  RecordingArmIo(arm::ArmDriver& driver, std::vector<const SendTimingBus*> buses, std::size_t capacity)
      : driver_(driver), buses_(std::move(buses)), records_(capacity) {}
  [[nodiscard]] int dof() const override { return driver_.dof(); }
  [[nodiscard]] bool exchange(const arm::JointCommand& command, arm::JointFeedback& feedback,
                              Clock::time_point deadline) override {
    const bool ok = driver_.exchange(command, feedback, deadline);
    if (count_ < records_.size()) {
      ExchangeRecord& r = records_[count_++];
      r.ok = ok;
      Clock::time_point last_send{};
      for (const SendTimingBus* b : buses_) last_send = std::max(last_send, b->lastSend());
      r.slack_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - last_send).count();
      r.bus_off = driver_.health().bus_off;
      r.fresh = feedback.fresh;
      r.fault = feedback.fault;
      r.consecutive_missed = feedback.consecutive_missed;
    }
    return ok;
  }
  bool enableAll(std::chrono::milliseconds timeout) override { return driver_.enableAll(timeout); }
  void disableAll() override { driver_.disableAll(); }
  [[nodiscard]] arm::BusHealth health() const override { return driver_.health(); }

  /// After the torque thread has been joined.
  [[nodiscard]] std::vector<ExchangeRecord> records() const {
    return {records_.begin(), records_.begin() + static_cast<std::ptrdiff_t>(count_)};
  }

 private:
  arm::ArmDriver& driver_;
  std::vector<const SendTimingBus*> buses_;
  std::vector<ExchangeRecord> records_;
  std::size_t count_ = 0;
};

// ---- the scripted planner -------------------------------------------------------------------------

/// Smooth joint-space move of joint j by sign_j * amplitude around q_start: 2 s cosine out, 0.5 s
/// rest, 2 s cosine back, 0.5 s rest, repeating. Peak velocity amplitude * pi / 4 [rad/s], peak
/// acceleration amplitude * pi^2 / 8 [rad/s^2].
struct Shuttle {
  Eigen::VectorXd q_start;
  double t0_s = 0.0;  ///< start of the first move, CLOCK_MONOTONIC. [s]
  double amplitude_rad = 0.25;
  static constexpr double kMove_s = 2.0;
  static constexpr double kPeriod_s = 5.0;
  static constexpr std::array<double, kDof> kSign{1, -1, 1, 1, -1, 1, -1};

  [[nodiscard]] double peakVelocity() const { return amplitude_rad * M_PI / 4; }
  [[nodiscard]] double peakAcceleration() const { return amplitude_rad * M_PI * M_PI / 8; }

  /// Path parameter s in [0, 1] and its derivatives at t.
  void sample(double t_s, double& s, double& ds, double& dds) const {
    const double tau = std::fmod(std::max(0.0, t_s - t0_s), kPeriod_s);
    const double w = M_PI / kMove_s;
    s = ds = dds = 0.0;
    if (tau < kMove_s) {
      s = 0.5 * (1 - std::cos(w * tau));
      ds = 0.5 * w * std::sin(w * tau);
      dds = 0.5 * w * w * std::cos(w * tau);
    } else if (tau < kMove_s + 0.5) {
      s = 1.0;
    } else if (tau < 2 * kMove_s + 0.5) {
      const double u = tau - kMove_s - 0.5;
      s = 0.5 * (1 + std::cos(w * u));
      ds = -0.5 * w * std::sin(w * u);
      dds = -0.5 * w * w * std::cos(w * u);
    }
  }
};

struct PlannerScript {
  double move_start_s = 2.0;  ///< loop time at which the move begins. [s]
  /// Loop time from which no plan is published. [s]
  double plans_until_s = std::numeric_limits<double>::infinity();
  /// Loop time from which no heartbeat is sent. [s]
  double beats_until_s = std::numeric_limits<double>::infinity();
};

// ---- one row ------------------------------------------------------------------------------------

struct RowConfig {
  std::string name;
  std::vector<std::string> simarm_flags;  ///< fault injection
  std::string q0 = "ready";               ///< cosmik-simarm --q0
  double run_s = 3.0;                     ///< loop time of the row. [s]
  /// Nominal: at run_s request a disable (stop, hold, disable) and end once kDisabled.
  bool disable_at_end = false;
  /// End this long after the loop entered kDisabled. [s] (the simulated arm has no brakes)
  double after_disabled_s = 0.1;
  std::chrono::milliseconds enable_timeout{2000};
  PlannerScript planner;
};

struct RowResult {
  bool enabled = false;
  std::string enable_error;
  bool fifo = false;  ///< the torque thread ran SCHED_FIFO
  std::vector<std::string> rt_warnings;
  std::uint64_t cycles = 0;
  std::vector<TelemetrySample> telemetry;
  std::vector<ExchangeRecord> records;
  std::uint64_t ring_dropped = 0;
  rt::LatencySummary wake;
  std::uint64_t skipped_deadlines = 0;
  std::uint64_t overruns = 0;
  std::array<arm::MotorCounters, kDof> motor{};
  std::string child_output;
  /// When cosmik-simarm was held off the CPU (its --held-off-log): start on CLOCK_MONOTONIC [ns]
  /// and length [us].
  std::vector<test::HeldOff> sim_held_off;
  bool child_clean_exit = false;
  std::int64_t last_beat_ns = 0;   ///< the planner's last heartbeat. [ns]
  std::int64_t last_plan_t_ns = 0; ///< t_start of the last plan published. [ns]
  std::uint64_t plans_published = 0;
  /// Every attempt of runRowRetryingStalls hit a host stall (never under COSMIK_STRICT_TIMING=1).
  bool host_stalled = false;
};

/// The loop's defaults, but replies are collected for as long as the driver config expects them
/// (reply_deadline_us: 800 in the shipped file) instead of the default 500 us: on this shared
/// machine the wake-up alone takes up to ~0.4 ms at p99 even under SCHED_FIFO, and the budget
/// counts from the scheduled release. The 200 us left cover the compute (~50 us).
TorqueLoopConfig loopConfig(const arm::ArmDriverConfig& arm) {
  TorqueLoopConfig c;
  c.reply_budget = arm.reply_deadline;
  return c;
}

/// The torque loop of a row and what it is wired to besides the arm: the planner link (plans and
/// heartbeat from the scripted planner, the measured state back) and the telemetry the test
/// drains. The one place here that knows TorqueLoop's constructor and ports.
class LoopUnderTest {
 public:
  LoopUnderTest(const model::RobotDescription& robot, arm::ArmIo& io, const TorqueLoopConfig& config)
      : loop_(robot, pandaGains(), config, TorqueLoopPorts{io, link_, humans_, telemetry_}) {}

  [[nodiscard]] TorqueLoop& loop() { return loop_; }
  [[nodiscard]] TelemetryRing& telemetry() { return telemetry_; }
  /// Planner thread: the newest state the loop published.
  [[nodiscard]] const RobotStateSample& state() { return link_.states.readFromReader(); }
  /// Planner thread: one iteration done at `t`.
  void beat(rt::MonotonicClock::time_point t) { link_.heartbeat.beatFromPlanner(t.time_since_epoch().count()); }
  /// Planner thread: the plan to fill in, then publishPlan().
  [[nodiscard]] control::Plan& nextPlan() {
    PlannerCommand& c = link_.commands.writerSlot();
    c.kind = PlannerCommand::Kind::kFollow;
    return c.plan;
  }
  void publishPlan() { link_.commands.publishFromWriter(); }

 private:
  PlannerLink link_;
  rt::TripleBuffer<HumanFrame> humans_;  // nobody: these rows test the loop against the arm
  TelemetryRing telemetry_;
  TorqueLoop loop_;  // last: built on the members above
};

/// Runs one row: spawns cosmik-simarm on a fresh loopback bus, waits for it, enables from the
/// torque thread right before the loop starts (an enabled motor without commands applies no
/// torque, so the arm would sag), runs, stops everything and collects what happened.
RowResult runRow(const RowConfig& cfg, const model::RobotDescription& desc) {
  RowResult r;
  arm::ArmDriverConfig config = arm::loadArmDriverConfigFile(simArmYaml());
  std::vector<std::string> args{COSMIK_SIMARM_BIN, "--config", simArmYaml(), "--q0", cfg.q0, "--seconds",
                                std::to_string(static_cast<int>(cfg.run_s) + 30)};
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    const std::string bus = freeBusName(cfg.name + std::to_string(b));
    config.buses[b].uri = "loopback:" + bus + ":0/2";
    args.insert(args.end(), {"--bus", "loopback:" + bus + ":1/2"});
  }
  args.insert(args.end(), cfg.simarm_flags.begin(), cfg.simarm_flags.end());
  const std::string files = "/tmp/cosmik_simarm_" + cfg.name + "_" + std::to_string(::getpid());
  const std::string held_off_path = files + ".held_off", stdout_path = files + ".log", stderr_path = files + ".stderr";
  args.insert(args.end(), {"--held-off-log", held_off_path});
  std::vector<std::unique_ptr<can::CanBus>> buses;
  std::vector<const SendTimingBus*> timed_buses;
  for (const arm::BusConfig& b : config.buses) {
    auto bus = std::make_unique<SendTimingBus>(arm::makeBus(b.uri, b.fd()));
    timed_buses.push_back(bus.get());
    buses.push_back(std::move(bus));
  }
  auto driver = std::make_unique<arm::ArmDriver>(config, std::move(buses));

  const bool rt_permitted = rt::realtimeSchedulingPermitted();
  // As the daemon does at start-up: no page fault in the torque thread once it runs.
  static const rt::SetupWarnings lock_warnings = rt::lockProcessMemory(rt::RealtimePolicy::kIgnore);
  r.rt_warnings = lock_warnings;
  // stdout alone is the summary the rows read.
  test::ChildProcess child(args, stdout_path, stderr_path,
                           test::ChildPlacement{rt_permitted ? kSimArmFifoPriority : 0, {kTorqueCpu}});

  const std::size_t capacity = static_cast<std::size_t>((cfg.run_s + 5.0) * 1000.0);
  RecordingArmIo io(*driver, timed_buses, capacity);
  const auto rig = std::make_unique<LoopUnderTest>(desc, io, loopConfig(config));
  TorqueLoop& loop = rig->loop();
  TelemetryRing& telemetry = rig->telemetry();
  rt::PeriodicLoopConfig pc;
  pc.period = std::chrono::nanoseconds(kPeriodNs);
  rt::PeriodicLoop periodic(pc);

  std::atomic<bool> stop_loop{false}, stop_planner{false};
  std::atomic<std::int64_t> last_beat_ns{0}, last_plan_t_ns{0};
  std::atomic<std::uint64_t> plans_published{0};

  std::thread torque([&] {
    rt::ThreadConfig tc;
    tc.name = "cosmik-torque";
    tc.fifo_priority = rt_permitted ? kTorqueFifoPriority : 0;
    tc.cpu_affinity = {kTorqueCpu};
    tc.stack_prefault_bytes = 256 * 1024;
    for (std::string& w : rt::configureCurrentThread(tc, rt::RealtimePolicy::kIgnore)) r.rt_warnings.push_back(std::move(w));
    r.fifo = ::sched_getscheduler(0) == SCHED_FIFO;
    // The plant runs (and the arm falls, passive) from the child's start: enable in short rounds
    // until some motor answered, which marks the child as up, then once more with the row's
    // timeout unless that first success already enabled everything.
    const auto up_deadline = Clock::now() + 10s;
    bool up = false;
    while (!up && Clock::now() < up_deadline) {
      r.enabled = io.enableAll(5ms);
      for (int j = 0; j < kDof; ++j) up = up || driver->counters(j).replies > 0;
    }
    if (!r.enabled) r.enabled = io.enableAll(cfg.enable_timeout);
    if (!r.enabled) r.enable_error = driver->lastError();
    r.cycles = runTorqueLoop(loop, periodic, stop_loop);
  });

  std::thread planner([&] {
    rt::ThreadConfig tc;
    tc.name = "cosmik-plan";
    tc.fifo_priority = rt_permitted ? kPlannerFifoPriority : 0;
    static_cast<void>(rt::configureCurrentThread(tc, rt::RealtimePolicy::kIgnore));
    Shuttle shuttle;
    bool have_start = false;
    std::int64_t t0_ns = 0;
    std::uint64_t sequence = 0;
    auto next = rt::MonotonicClock::now();
    while (!stop_planner.load()) {
      next += 20ms;
      const timespec ts = rt::MonotonicClock::toTimespec(next);
      ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
      const RobotStateSample& s = rig->state();
      if (s.t_ns == 0) continue;  // no cycle yet
      if (t0_ns == 0) t0_ns = s.t_ns;
      const auto now = rt::MonotonicClock::now();
      const double loop_t = seconds(now.time_since_epoch().count() - t0_ns);
      if (loop_t < cfg.planner.beats_until_s) {
        rig->beat(now);
        last_beat_ns.store(now.time_since_epoch().count());
      }
      if (loop_t < cfg.planner.move_start_s || loop_t >= cfg.planner.plans_until_s) continue;
      if (!have_start) {  // the move starts where the arm holds, as measured
        shuttle.q_start = Eigen::VectorXd::Zero(kDof);
        for (int j = 0; j < kDof; ++j) shuttle.q_start[j] = s.q_rad[j];
        shuttle.t0_s = seconds(t0_ns) + cfg.planner.move_start_s;
        have_start = true;
      }
      control::Plan& p = rig->nextPlan();
      const double t_start = seconds(now.time_since_epoch().count());
      p.sequence = ++sequence;
      p.t_start_ns = now.time_since_epoch().count();
      p.dt_s = kPlanStage_s;
      p.dof = kDof;
      p.stages = 50;
      double sv = 0, dsv = 0, ddsv = 0;
      shuttle.sample(t_start, sv, dsv, ddsv);
      for (int j = 0; j < kDof; ++j) {
        p.q0_rad[j] = shuttle.q_start[j] + Shuttle::kSign[j] * shuttle.amplitude_rad * sv;
        p.v0_rad_s[j] = Shuttle::kSign[j] * shuttle.amplitude_rad * dsv;
      }
      for (int i = 0; i < p.stages; ++i) {  // stage accelerations sampled at the stage midpoints
        shuttle.sample(t_start + (i + 0.5) * p.dt_s, sv, dsv, ddsv);
        for (int j = 0; j < kDof; ++j)
          p.a_rad_s2[static_cast<std::size_t>(i)][j] = Shuttle::kSign[j] * shuttle.amplitude_rad * ddsv;
      }
      rig->publishPlan();
      last_plan_t_ns.store(now.time_since_epoch().count());
      plans_published.fetch_add(1);
    }
  });

  // Drain telemetry and decide when the row ends.
  r.telemetry.reserve(capacity);
  bool disable_requested = false;
  std::int64_t disabled_at_ns = -1;
  const auto wall_limit = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(cfg.run_s + 10.0));
  TelemetrySample sample;
  for (bool done = false; !done && Clock::now() < wall_limit;) {
    std::this_thread::sleep_for(1ms);
    while (telemetry.tryPop(sample)) {
      r.telemetry.push_back(sample);
      const double loop_t = seconds(sample.t_ns - r.telemetry.front().t_ns);
      if (sample.mode == LoopMode::kDisabled && disabled_at_ns < 0) disabled_at_ns = sample.t_ns;
      if (disabled_at_ns >= 0 && seconds(sample.t_ns - disabled_at_ns) >= cfg.after_disabled_s) done = true;
      if (loop_t >= cfg.run_s) {
        if (!cfg.disable_at_end) done = true;
        if (cfg.disable_at_end && !disable_requested) {
          loop.requestDisableFromNonRT();
          disable_requested = true;
        }
      }
    }
  }
  stop_loop.store(true);
  torque.join();
  stop_planner.store(true);
  planner.join();
  while (telemetry.tryPop(sample)) r.telemetry.push_back(sample);
  driver->disableAll();
  r.records = io.records();
  r.ring_dropped = telemetry.droppedCount();
  r.wake = periodic.wakeLatency().summary();
  r.skipped_deadlines = periodic.missedCycles();
  r.overruns = periodic.overruns();
  for (int j = 0; j < kDof; ++j) r.motor[static_cast<std::size_t>(j)] = driver->counters(j);
  r.last_beat_ns = last_beat_ns.load();
  r.last_plan_t_ns = last_plan_t_ns.load();
  r.plans_published = plans_published.load();
  r.child_clean_exit = child.stop(SIGTERM, 2s) == 0;
  r.child_output = child.log();
  if (const std::string err = child.stderrLog(); !err.empty()) std::fputs(err.c_str(), stderr);
  r.sim_held_off = test::readHeldOffLog(held_off_path);
  for (const std::string& f : {held_off_path, stdout_path, stderr_path}) std::remove(f.c_str());
  return r;
}

// ---- shared checks ----------------------------------------------------------------------------

const model::RobotDescription& panda() {
  static const model::RobotDescription desc = model::loadRobotDescription(pandaYaml());
  return desc;
}

const model::JointLimits& limits(int j) { return panda().model.joints[static_cast<std::size_t>(j)].limits; }

/// Index of the first telemetry sample in `mode`, or -1.
long firstIn(const RowResult& r, LoopMode mode, std::size_t from = 0) {
  for (std::size_t i = from; i < r.telemetry.size(); ++i)
    if (r.telemetry[i].mode == mode) return static_cast<long>(i);
  return -1;
}

/// Cycles in which at least one joint's reply missed the deadline (late or lost).
std::size_t cyclesWithMiss(const RowResult& r, std::size_t from, std::size_t to) {
  std::size_t n = 0;
  for (std::size_t i = from; i < std::min(to, r.records.size()); ++i) {
    bool all = true;
    for (int j = 0; j < kDof; ++j) all = all && r.records[i].fresh[static_cast<std::size_t>(j)];
    n += all ? 0 : 1;
  }
  return n;
}

std::uint32_t worstConsecutiveMiss(const RowResult& r, std::size_t from, std::size_t to) {
  std::uint32_t worst = 0;
  for (std::size_t i = from; i < std::min(to, r.records.size()); ++i)
    for (int j = 0; j < kDof; ++j) worst = std::max(worst, r.records[i].consecutive_missed[static_cast<std::size_t>(j)]);
  return worst;
}

/// The reply budget the rows run with. [ns]
std::int64_t replyBudgetNs() {
  static const std::int64_t budget_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                            loopConfig(arm::loadArmDriverConfigFile(simArmYaml())).reply_budget).count();
  return budget_ns;
}

/// Commands sent with less than this left until their reply deadline are not expected to get
/// their replies in time (each answer crosses the kernel twice and wakes two processes): the
/// torque thread was held off.
constexpr std::int64_t kMinSlackNs = 200'000;

/// True when the host explains why exchange i missed a reply: the torque thread sent its
/// commands with less than kMinSlackNs to go, or cosmik-simarm was held off the CPU during the cycle (a late
/// plant step is seen only at its deadline: the stall may have begun one step earlier).
bool missExplainedByHost(const RowResult& r, std::size_t i) {
  if (r.records[i].slack_ns < kMinSlackNs) return true;
  const std::int64_t cycle_ns = r.telemetry[i].t_ns, deadline_ns = cycle_ns + replyBudgetNs();
  return test::heldOffDuring(r.sim_held_off, cycle_ns, deadline_ns + kPeriodNs);
}

void printRow(const std::string& name, const RowResult& r) {
  std::printf("[%s] torque thread %s%s, enable %s%s, %llu cycles, wake latency p50 %.1f us p99 %.1f us max %.1f us, "
              "skipped deadlines %llu, overruns %llu, telemetry %zu (ring drops %llu), plans %llu\n",
              name.c_str(), r.fifo ? "SCHED_FIFO" : "SCHED_OTHER", r.rt_warnings.empty() ? "" : " (rt warnings)",
              r.enabled ? "ok" : "failed: ", r.enabled ? "" : r.enable_error.c_str(),
              static_cast<unsigned long long>(r.cycles), r.wake.p50.count() * 1e-3, r.wake.p99.count() * 1e-3,
              r.wake.max.count() * 1e-3, static_cast<unsigned long long>(r.skipped_deadlines),
              static_cast<unsigned long long>(r.overruns), r.telemetry.size(),
              static_cast<unsigned long long>(r.ring_dropped), static_cast<unsigned long long>(r.plans_published));
  std::printf("[%s] modes:", name.c_str());
  for (std::size_t i = 0; i < r.telemetry.size(); ++i)
    if (i == 0 || r.telemetry[i].mode != r.telemetry[i - 1].mode)
      std::printf(" %s@%.3fs", toString(r.telemetry[i].mode), seconds(r.telemetry[i].t_ns - r.telemetry.front().t_ns));
  if (!r.telemetry.empty()) {
    const TelemetrySample& last = r.telemetry.back();
    std::printf("; fault %s joint %d; counters: missed replies %llu, faults %llu, stale %llu, heartbeat losses %llu, "
                "rejected %llu, clamps %llu\n",
                toString(last.fault_reason), last.fault_joint, static_cast<unsigned long long>(last.counters.missed_replies),
                static_cast<unsigned long long>(last.counters.faults), static_cast<unsigned long long>(last.counters.stale_plans),
                static_cast<unsigned long long>(last.counters.heartbeat_losses),
                static_cast<unsigned long long>(last.counters.rejected_plans),
                static_cast<unsigned long long>(last.counters.clamps));
  }
  std::uint64_t replies = 0, late = 0, missed = 0;
  for (const arm::MotorCounters& m : r.motor) {
    replies += m.replies;
    late += m.late_replies;
    missed += m.missed;
  }
  if (!r.telemetry.empty()) {
    const TelemetrySample& s0 = r.telemetry.front();
    double v0 = 0.0, dq0 = 0.0;
    for (int j = 0; j < kDof; ++j) {
      v0 = std::max(v0, std::abs(s0.v_rad_s[j]));
      dq0 = std::max(dq0, std::abs(s0.q_rad[j] - qReady()[j]));
    }
    std::printf("[%s] first cycle: max |v| %.3f rad/s, max |q - q_ready| %.4f rad\n", name.c_str(), v0, dq0);
  }
  std::size_t miss_cycles = 0, stall_cycles = 0;
  for (std::size_t i = 0; i < std::min(r.records.size(), r.telemetry.size()); ++i) {
    bool all = true;
    for (int j = 0; j < kDof; ++j) all = all && r.records[i].fresh[static_cast<std::size_t>(j)];
    miss_cycles += all ? 0 : 1;
    stall_cycles += !all && missExplainedByHost(r, i) ? 1 : 0;
  }
  std::printf("[%s] driver: replies %llu, late %llu, missed %llu; cycles with a miss %zu, of which during a host stall "
              "%zu (cosmik-simarm held off the CPU %zu times)\n",
              name.c_str(), static_cast<unsigned long long>(replies), static_cast<unsigned long long>(late),
              static_cast<unsigned long long>(missed), miss_cycles, stall_cycles, r.sim_held_off.size());
  std::printf("[%s] %s\n", name.c_str(), r.child_output.substr(0, r.child_output.find('\n')).c_str());
}

/// Index of the first exchange in which every joint answered, or -1.
long firstCompleteFeedback(const RowResult& r) {
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    bool all = r.records[i].ok;
    for (int j = 0; j < kDof; ++j) all = all && r.records[i].fresh[static_cast<std::size_t>(j)];
    if (all) return static_cast<long>(i);
  }
  return -1;
}

/// What holds in every row: one telemetry record and one exchange per cycle on the 1 ms grid
/// (telemetry keeps flowing in every mode), the measured arm inside its joint position limits and
/// never faster than the loop's velocity fault threshold ((1 + v_fault_fraction) v_max: the arm
/// falls passively until the loop's first command acts, and with 20 % frame loss the loop holds
/// nothing before it faults), every command finite and within the torque limits, and a clean
/// child exit.
/// Limits are checked until the loop disables: from then on the motors are to be switched off
/// and a real arm holds on its brakes, while the simulated one (no brakes) falls.
void expectCommonInvariants(const RowResult& r) {
  ASSERT_FALSE(r.telemetry.empty());
  EXPECT_EQ(r.telemetry.size(), r.cycles) << "one telemetry record per cycle";
  EXPECT_EQ(r.ring_dropped, 0u);
  EXPECT_EQ(r.records.size(), r.cycles) << "one exchange per cycle";
  const TorqueLoopConfig defaults;
  std::size_t bad_seq = 0, bad_limit = 0;
  std::string first_limit;
  // The loop reports q = 0 for a joint it has never heard from: that is no measurement.
  std::array<bool, kDof> heard{};
  const long complete = firstCompleteFeedback(r);
  for (std::size_t i = 0; i < r.telemetry.size(); ++i) {
    const TelemetrySample& s = r.telemetry[i];
    if (i < r.records.size())
      for (int j = 0; j < kDof; ++j)
        heard[static_cast<std::size_t>(j)] = heard[static_cast<std::size_t>(j)] ||
                                             (r.records[i].ok && r.records[i].fresh[static_cast<std::size_t>(j)]);
    if (s.counters.cycles != i + 1) ++bad_seq;
    if (i > 0 && (s.t_ns <= r.telemetry[i - 1].t_ns || (s.t_ns - r.telemetry[0].t_ns) % kPeriodNs != 0)) ++bad_seq;
    for (int j = 0; j < kDof; ++j) {
      const model::JointLimits& l = limits(j);
      if (!heard[static_cast<std::size_t>(j)] || s.mode == LoopMode::kDisabled) continue;
      // A joint without a usable reply in a fault cycle, and every joint before the first complete
      // feedback, gets motor-side damping (kd, no torque command); tau_cmd then only estimates
      // what the motor applies, and the motor saturates it.
      const auto sj = static_cast<std::size_t>(j);
      const bool lost = i < r.records.size() && (!(r.records[i].ok && r.records[i].fresh[sj]) || r.records[i].fault[sj]);
      const bool pose_known = complete >= 0 && static_cast<std::size_t>(complete) <= i;
      const bool torque_ok =
          (s.mode == LoopMode::kFault && (lost || !pose_known)) || std::abs(s.tau_cmd_Nm[j]) <= l.tau_max_Nm;
      const bool ok = s.q_rad[j] >= l.q_min_rad && s.q_rad[j] <= l.q_max_rad &&
                      std::abs(s.v_rad_s[j]) <= (1.0 + defaults.v_fault_fraction) * l.v_max_rad_s &&
                      std::isfinite(s.tau_cmd_Nm[j]) && torque_ok;
      if (!ok && bad_limit++ == 0)
        first_limit = "cycle " + std::to_string(i) + " joint " + std::to_string(j + 1) + ": q " + std::to_string(s.q_rad[j]) +
                      " v " + std::to_string(s.v_rad_s[j]) + " tau " + std::to_string(s.tau_cmd_Nm[j]);
    }
  }
  EXPECT_EQ(bad_seq, 0u) << "telemetry out of order or off the period grid";
  EXPECT_EQ(bad_limit, 0u) << "outside a joint limit, first at " << first_limit;
  EXPECT_TRUE(r.child_clean_exit) << r.child_output;
  EXPECT_NE(r.child_output.find("simarm: frames in"), std::string::npos) << r.child_output;
}

/// Checks the reaction to a fault latched at telemetry index `f`: kFault for fault_damping_time
/// (disabled in the first cycle at or after it), gravity minus damping on every joint (the
/// damping on the motor for joints without a usable reply), motor-side damping only on all
/// joints while no complete feedback has been seen (the pose for the gravity torque is
/// unknown), then kDisabled
/// with zero commands and the reason latched, and telemetry still flowing.
void expectDampingStopThenDisabled(const RowResult& r, long f, FaultReason reason, int joint) {
  ASSERT_GE(f, 0) << "no fault";
  const TorqueLoopConfig defaults;
  const control::FollowerGains gains = pandaGains();
  const TelemetrySample& first = r.telemetry[static_cast<std::size_t>(f)];
  EXPECT_EQ(first.fault_reason, reason) << toString(first.fault_reason);
  EXPECT_EQ(first.fault_joint, joint);
  EXPECT_TRUE(first.events & kEventFault);
  EXPECT_EQ(first.counters.faults, 1u);
  const long d = firstIn(r, LoopMode::kDisabled, static_cast<std::size_t>(f));
  ASSERT_GE(d, 0) << "never disabled";
  const std::int64_t damping_ns = r.telemetry[static_cast<std::size_t>(d)].t_ns - first.t_ns;
  EXPECT_GE(damping_ns, defaults.fault_damping_time.count());
  // Disabled in the first cycle at or after the damping time (cycles skipped after a late
  // wake-up leave no sample, so the bound is on the cycle before).
  ASSERT_GT(d, f);
  EXPECT_LT(r.telemetry[static_cast<std::size_t>(d - 1)].t_ns - first.t_ns, defaults.fault_damping_time.count());
  model::RneaWorkspace ws(kDof);
  Eigen::VectorXd q(kDof), g(kDof);
  const long complete = firstCompleteFeedback(r);
  std::size_t bad_damping = 0, gravity_cycles = 0;
  for (long i = f; i < d; ++i) {
    const TelemetrySample& s = r.telemetry[static_cast<std::size_t>(i)];
    if (s.mode != LoopMode::kFault) ++bad_damping;
    const bool pose_known = complete >= 0 && complete <= i;
    gravity_cycles += pose_known ? 1 : 0;
    for (int j = 0; j < kDof; ++j) q[j] = s.q_rad[j];
    model::gravityTorque(panda().model, q, g, ws);
    for (int j = 0; j < kDof; ++j) {
      const double kd = gains.kd_Nms_rad[static_cast<std::size_t>(j)];
      // A lost joint gets the same torque, its damping applied on the motor with its own velocity;
      // the motor saturates it at the joint's limit.
      const double expect = std::clamp((pose_known ? g[j] : 0.0) - kd * s.v_rad_s[j], -limits(j).tau_max_Nm,
                                       limits(j).tau_max_Nm);
      if (std::abs(s.tau_cmd_Nm[j] - expect) > 1e-6) ++bad_damping;
    }
  }
  std::printf("fault at cycle %ld: %zu damping cycles with gravity compensation, %zu without (no complete feedback yet)\n",
              f, gravity_cycles, static_cast<std::size_t>(d - f) - gravity_cycles);
  EXPECT_EQ(bad_damping, 0u) << "fault mode with g(q) - kd v (kd on the motor for lost joints), -kd v on all joints "
                                "before a complete feedback";
  std::size_t disabled = 0, bad_disabled = 0;
  for (std::size_t i = static_cast<std::size_t>(d); i < r.telemetry.size(); ++i) {
    const TelemetrySample& s = r.telemetry[i];
    bool ok = s.mode == LoopMode::kDisabled && s.fault_reason == reason;
    for (int j = 0; j < kDof; ++j) ok = ok && s.tau_cmd_Nm[j] == 0.0;
    bad_disabled += ok ? 0 : 1;
    ++disabled;
  }
  EXPECT_EQ(bad_disabled, 0u) << "disabled: zero command, reason latched";
  EXPECT_GE(disabled, 50u) << "telemetry keeps flowing while disabled";
}

/// The first exchange after which some joint had missed `limit` replies in a row, or -1.
long firstConsecutiveMiss(const RowResult& r, std::uint32_t limit) {
  for (std::size_t i = 0; i < r.records.size(); ++i)
    for (int j = 0; j < kDof; ++j)
      if (r.records[i].consecutive_missed[static_cast<std::size_t>(j)] >= limit) return static_cast<long>(i);
  return -1;
}

int lowestJointAtMiss(const RowResult& r, long i, std::uint32_t limit) {
  for (int j = 0; j < kDof; ++j)
    if (r.records[static_cast<std::size_t>(i)].consecutive_missed[static_cast<std::size_t>(j)] >= limit) return j;
  return -1;
}

/// Missed replies in a row that make the loop fault (the rows run loopConfig's value).
std::uint32_t missLimit() { return loopConfig(arm::ArmDriverConfig{}).missed_reply_limit; }

// ---- quantities of the bounds ---------------------------------------------------------------

/// One code step of the motor's reply/command fields, joint side: position (16 bit), velocity
/// and torque (12 bit) over the motor model's ranges, through the gear ratio.
struct JointQuanta {
  double q_rad, v_rad_s, tau_Nm;
};
JointQuanta quanta(int j) {
  static const arm::ArmDriverConfig c = arm::loadArmDriverConfigFile(simArmYaml());
  const arm::MotorConfig& m = c.motors[static_cast<std::size_t>(j)];
  return {(m.ranges.p_max_rad - m.ranges.p_min_rad) / 65535.0 / m.gear_ratio,
          (m.ranges.v_max_rad_s - m.ranges.v_min_rad_s) / 4095.0 / m.gear_ratio,
          (m.ranges.t_max_nm - m.ranges.t_min_nm) / 4095.0 * m.gear_ratio};
}

/// Bound on |q_ref - q| while following a reference with peak velocity v_pk and acceleration
/// a_pk (0, 0 for a hold). The rigid-body feed-forward misses the plant's rotor inertia, viscous
/// damping and dry friction (sim::PlantConfig, what cosmik-simarm runs), and the 12-bit fields
/// leave half a torque step and half a velocity step (times kd) of torque unaccounted: the PD
/// pays for that torque d_j with an error d_j / kp_j at quasi-static tracking; twice that is the
/// bound. Over the bus, the command computed from the state at t acts during [t + 1 ms, t + 2 ms],
/// and a late reply makes the state one more cycle old: the arm lags the reference by up to
/// v_pk * 3 ms. Plus one position code step and 0.5 mrad for the plan's zero-order hold.
double trackingBound(int j, double v_pk, double a_pk) {
  const sim::PlantConfig plant;
  const control::FollowerGains gains = pandaGains();
  const auto sj = static_cast<std::size_t>(j);
  const JointQuanta k = quanta(j);
  const double d = plant.armature_kgm2[sj] * a_pk + plant.damping_Nms_rad[sj] * v_pk + plant.frictionloss_Nm[sj] +
                   0.5 * k.tau_Nm + 0.5 * gains.kd_Nms_rad[sj] * k.v_rad_s;
  return 2.0 * d / gains.kp_Nm_rad[sj] + v_pk * 3e-3 + k.q_rad + 5e-4;
}


/// Longest time between two cycles' releases: a late wake-up and a stall inside a cycle both
/// show as deadlines the PeriodicLoop skipped. [ns]
std::int64_t longestCycleGapNs(const RowResult& r) {
  std::int64_t gap_ns = 0;
  for (std::size_t i = 1; i < r.telemetry.size(); ++i) gap_ns = std::max(gap_ns, r.telemetry[i].t_ns - r.telemetry[i - 1].t_ns);
  return std::max(gap_ns, static_cast<std::int64_t>(r.wake.max.count()));
}

/// Cycles in which every motor must have been silent, before answering again, for an attempt to
/// count as a host stall. Fewer (one late reply, one silent cycle of the whole bus) is a defect.
constexpr std::uint32_t kStallCycles = 3;

/// The first exchange after which every motor had missed `cycles` replies in a row, if some motor
/// answered again later (the whole bus fell silent, then came back); else -1.
long wholeBusSilenceThenBack(const RowResult& r, std::uint32_t cycles) {
  long silent = -1;
  for (std::size_t i = 0; i < r.records.size(); ++i) {
    bool all = true, any_fresh = false;
    for (int j = 0; j < kDof; ++j) {
      all = all && r.records[i].consecutive_missed[static_cast<std::size_t>(j)] >= cycles;
      any_fresh = any_fresh || r.records[i].fresh[static_cast<std::size_t>(j)];
    }
    if (silent < 0 && all) silent = static_cast<long>(i);
    if (silent >= 0 && any_fresh) return silent;
  }
  return -1;
}

/// Attempts of a row before it is skipped as spoilt by the host (runRowRetryingStalls).
constexpr int kAttempts = 3;

/// The UDP fallback shares the host with everything else: on this 2-core machine at load 3-7, both
/// processes are held off the CPU for several ms every few seconds even under SCHED_FIFO
/// (measured: cosmik-simarm 100-500 times per 12 s row for > 0.3 ms; all seven motors silent
/// together for >= 3 cycles, then answering again; the torque thread 1-8 ms late, at times 100 ms). Such an attempt is reported and repeated, up to
/// three in all (then the row is skipped with that message): one whose torque thread was held off
/// for >= 10 ms or during which the hypervisor took 5 % of the CPU time or more (late wake-ups,
/// stalls inside cycles; its limits are not judged either), one in
/// which every motor was silent for kStallCycles or more and then answered again, whether that made
/// the loop fault (as on a silent bus: the reaction is asserted here and in the traffic-stop row)
/// or, shorter than missed_reply_limit, not, and a missed-replies fault whose misses all fell into
/// measured host stalls (missExplainedByHost). Anything else is
/// judged by the row; the nominal row fails on one late reply outside a measured host stall. With
/// COSMIK_STRICT_TIMING=1 (a robot PC: PREEMPT_RT, isolated cores) the first attempt counts and no
/// miss is excused.
///
/// Says whether attempt `attempt`, over which the hypervisor took `steal_share` of the CPU time,
/// is such an attempt (and why), after asserting what can be judged of it all the same.
bool spoiltByAHostStall(const RowConfig& cfg, const RowResult& r, int attempt, double steal_share) {
  const bool strict = test::strictTiming();
  const std::uint32_t limit = missLimit();
  // The tracking bound allows 3 ms of delay at peak speed; stalls of 6-9 ms were measured
  // inside it, one of 18 ms was not. A torque thread held off for >= 10 ms leaves the arm
  // without commands (beyond the motors' 50 ms timeout, they switch off and it falls): nothing
  // about the loop can be judged from such an attempt. Nor from one the host starved: in such
  // phases (20-35 % steal measured) the loop skipped a quarter of its deadlines in stalls of a
  // few ms each.
  const bool torque_stalled = longestCycleGapNs(r) >= 10 * kPeriodNs || steal_share >= test::kStarvedShare;
  if (strict || !torque_stalled) expectCommonInvariants(r);
  if (strict) return false;
  const long f = firstIn(r, LoopMode::kFault);
  if (torque_stalled && (f < 0 || cfg.simarm_flags.empty())) {
    std::printf("[%s] attempt %d: host stall, the torque thread was held off for %.1f ms at once, the hypervisor "
                "took %.1f %% of the CPU time (steal): repeating\n",
                cfg.name.c_str(), attempt, 1e-6 * static_cast<double>(longestCycleGapNs(r)), 100.0 * steal_share);
    return true;
  }
  if (f < 0) {
    const long silence = wholeBusSilenceThenBack(r, kStallCycles);
    if (silence < 0) return false;
    std::printf("[%s] attempt %d: host stall at %.3f s (all %d motors silent for %u cycles, then back): repeating\n",
                cfg.name.c_str(), attempt, seconds(r.telemetry[static_cast<std::size_t>(silence)].t_ns - r.telemetry.front().t_ns),
                kDof, r.records[static_cast<std::size_t>(silence)].consecutive_missed[0]);
    return true;
  }
  if (f >= static_cast<long>(r.records.size())) return false;
  bool whole_bus = true, came_back = false;
  for (int j = 0; j < kDof; ++j)
    whole_bus = whole_bus && r.records[static_cast<std::size_t>(f)].consecutive_missed[static_cast<std::size_t>(j)] >= limit;
  for (std::size_t i = static_cast<std::size_t>(f); i < r.records.size(); ++i)
    for (int j = 0; j < kDof; ++j) came_back = came_back || r.records[i].fresh[static_cast<std::size_t>(j)];
  // A missed-replies fault whose misses all fell into measured host stalls is one too, even
  // when part of the bus still answered (an injected fault's misses are not measured stalls).
  bool stalled_misses = r.telemetry[static_cast<std::size_t>(f)].fault_reason == FaultReason::kMissedReplies;
  for (long i = std::max(0L, f - static_cast<long>(limit) + 1); stalled_misses && i <= f; ++i)
    stalled_misses = missExplainedByHost(r, static_cast<std::size_t>(i));
  const double t_s = seconds(r.telemetry[static_cast<std::size_t>(f)].t_ns - r.telemetry.front().t_ns);
  if (whole_bus && came_back) {
    std::printf("[%s] attempt %d: host stall at %.3f s (all %d motors %u cycles silent, then back): faulted as "
                "documented, repeating\n",
                cfg.name.c_str(), attempt, t_s, kDof, limit);
    expectDampingStopThenDisabled(r, f, FaultReason::kMissedReplies, 0);
    return true;
  }
  if (stalled_misses) {
    std::printf("[%s] attempt %d: host stall at %.3f s (joint %d missed %u replies in a row while a process was "
                "held off the CPU): faulted as documented, repeating\n",
                cfg.name.c_str(), attempt, t_s, r.telemetry[static_cast<std::size_t>(f)].fault_joint + 1, limit);
    expectDampingStopThenDisabled(r, f, FaultReason::kMissedReplies, r.telemetry[static_cast<std::size_t>(f)].fault_joint);
    return true;
  }
  return false;  // a motor, or a bus that stayed silent: asserted by the row
}

/// Runs the row until a host stall does not spoil an attempt (spoiltByAHostStall), up to
/// kAttempts; host_stalled when it spoilt the last one too.
RowResult runRowRetryingStalls(const RowConfig& cfg) {
  RowResult r;
  const test::Attempts attempts = test::repeatWhileAHostStallSpoils(kAttempts, [&](int attempt) {
    const test::StealRecorder steal;
    const double t0_s = test::StealRecorder::now();
    r = runRow(cfg, panda());
    const double steal_share = steal.stealShareBetween(t0_s, test::StealRecorder::now());
    printRow(cfg.name, r);
    return spoiltByAHostStall(cfg, r, attempt, steal_share);
  });
  r.host_stalled = attempts.host_stalled;
  return r;
}

/// Ends a row whose every attempt met a host stall: skipped, visibly, rather than judged.
#define COSMIK_SKIP_IF_HOST_STALLED(r)                                                                  \
  if ((r).host_stalled)                                                                                 \
  GTEST_SKIP() << "three attempts, each with a host stall (a process held off the CPU for several ms: " \
                  "machine too loaded); COSMIK_STRICT_TIMING=1 makes this a failure"

// ---- rows -------------------------------------------------------------------------------------

TEST(TorqueLoopSimArm, HoldsThenTracksAScriptedPlanForTwelveSecondsWithoutAFault) {
  RowConfig cfg;
  cfg.name = "nominal";
  cfg.run_s = 11.9;  // 2 s hold, then two 5 s shuttle periods (ends in the final rest)
  cfg.disable_at_end = true;
  cfg.planner.move_start_s = 2.0;
  const RowResult r = runRowRetryingStalls(cfg);
  COSMIK_SKIP_IF_HOST_STALLED(r);
  ASSERT_TRUE(r.enabled) << r.enable_error;
  ASSERT_GE(r.telemetry.size(), 10'000u) << ">= 10 s at 1 kHz";

  const long tracking = firstIn(r, LoopMode::kTracking);
  ASSERT_GT(tracking, 0);
  const long stopping = firstIn(r, LoopMode::kStopping, static_cast<std::size_t>(tracking));
  ASSERT_GT(stopping, tracking) << "the disable request stops first";
  const long disabled = firstIn(r, LoopMode::kDisabled, static_cast<std::size_t>(stopping));
  ASSERT_GT(disabled, stopping);
  const TelemetrySample& last = r.telemetry.back();
  EXPECT_EQ(last.counters.faults, 0u);
  EXPECT_EQ(last.counters.rejected_plans, 0u);
  EXPECT_EQ(last.counters.stale_plans, 0u);
  EXPECT_EQ(last.counters.heartbeat_losses, 0u);
  EXPECT_EQ(last.counters.clamps, 0u);
  EXPECT_EQ(firstIn(r, LoopMode::kFault), -1);
  std::size_t wrong_mode = 0;
  for (long i = 0; i < tracking; ++i) wrong_mode += r.telemetry[static_cast<std::size_t>(i)].mode != LoopMode::kHold;
  for (long i = tracking; i < stopping; ++i) wrong_mode += r.telemetry[static_cast<std::size_t>(i)].mode != LoopMode::kTracking;
  EXPECT_EQ(wrong_mode, 0u) << "hold, then tracking until the disable request";
  EXPECT_NEAR(seconds(r.telemetry[static_cast<std::size_t>(tracking)].t_ns - r.telemetry.front().t_ns), 2.0, 0.05);
  // By time: cycles the PeriodicLoop skipped after a late wake-up (kSkip) leave no sample.
  EXPECT_GE(seconds(r.telemetry[static_cast<std::size_t>(stopping)].t_ns - r.telemetry[static_cast<std::size_t>(tracking)].t_ns), 9.8)
      << "tracked the two shuttle periods";

  // Hold: the first complete feedback latched the hold, not an earlier partial one (the arm was
  // passive until the loop's second command); after a 0.5 s catch transient it sits within the
  // static part of the bound.
  const long complete = firstCompleteFeedback(r);
  ASSERT_GE(complete, 0);
  std::size_t early_reference = 0, latch_mismatch = 0;
  for (long i = 0; i < complete; ++i)
    for (int j = 0; j < kDof; ++j) early_reference += r.telemetry[static_cast<std::size_t>(i)].q_ref_rad[j] != 0.0;
  for (int j = 0; j < kDof; ++j) {
    const TelemetrySample& latched = r.telemetry[static_cast<std::size_t>(complete)];
    latch_mismatch += latched.q_ref_rad[j] != latched.q_rad[j];
  }
  EXPECT_EQ(early_reference, 0u) << "no hold reference before the first complete feedback (cycle " << complete << ")";
  EXPECT_EQ(latch_mismatch, 0u) << "the hold latched the first complete feedback";
  Eigen::VectorXd hold_err = Eigen::VectorXd::Zero(kDof), track_err = Eigen::VectorXd::Zero(kDof);
  double sag = 0.0, transient = 0.0;
  const TelemetrySample& held = r.telemetry[static_cast<std::size_t>(tracking - 1)];
  for (int j = 0; j < kDof; ++j) sag = std::max(sag, std::abs(held.q_ref_rad[j] - qReady()[j]));
  for (long i = 1; i < tracking; ++i) {
    const TelemetrySample& s = r.telemetry[static_cast<std::size_t>(i)];
    for (int j = 0; j < kDof; ++j) {
      const double e = std::abs(s.q_ref_rad[j] - s.q_rad[j]);
      transient = std::max(transient, e);
      if (i >= 500) hold_err[j] = std::max(hold_err[j], e);
    }
  }
  for (long i = tracking; i < stopping; ++i) {
    const TelemetrySample& s = r.telemetry[static_cast<std::size_t>(i)];
    for (int j = 0; j < kDof; ++j) track_err[j] = std::max(track_err[j], std::abs(s.q_ref_rad[j] - s.q_rad[j]));
  }
  const Shuttle shape;
  std::printf("[nominal] hold latched %.2f mrad from q_ready, catch transient %.2f mrad\n", 1e3 * sag, 1e3 * transient);
  // The arm is passive from the child's start until the loop's second exchange: one or two 5 ms
  // enable rounds plus thread start, ~10-25 ms; joint 4 falls at up to ~130 rad/s^2 from the
  // ready pose (0.5 * 130 * 0.025^2 = 0.04 rad).
  EXPECT_LT(sag, 0.05) << "the arm was passive for a few ms only";
  EXPECT_LT(transient, 0.05);
  for (int j = 0; j < kDof; ++j) {
    const double hb = trackingBound(j, 0.0, 0.0), tb = trackingBound(j, shape.peakVelocity(), shape.peakAcceleration());
    std::printf("[nominal] joint %d: hold max |q_ref - q| %.3f mrad (bound %.3f), tracking %.3f mrad (bound %.3f)\n", j + 1,
                1e3 * hold_err[j], 1e3 * hb, 1e3 * track_err[j], 1e3 * tb);
    EXPECT_LT(hold_err[j], hb) << "joint " << j + 1;
    EXPECT_LT(track_err[j], tb) << "joint " << j + 1;
  }
  // The move really happened: the reference went out by the amplitude and came back.
  double excursion = 0.0;
  for (long i = tracking; i < stopping; ++i)
    excursion = std::max(excursion, std::abs(r.telemetry[static_cast<std::size_t>(i)].q_ref_rad[0] -
                                             r.telemetry[static_cast<std::size_t>(tracking)].q_ref_rad[0]));
  EXPECT_NEAR(excursion, shape.amplitude_rad, 0.01);

  // Replies: without injected faults every command is answered within its cycle's deadline.
  // cosmik-simarm answers each command as it arrives, so a missed or late reply is a defect
  // unless the host held one of the processes off the CPU at that time.
  const std::size_t n = r.records.size();
  const std::size_t late_cycles = cyclesWithMiss(r, 0, n);
  std::uint64_t replies = 0, late = 0, missed = 0;
  for (const arm::MotorCounters& m : r.motor) {
    replies += m.replies;
    late += m.late_replies;
    missed += m.missed;
  }
  std::printf("[nominal] %zu exchanges: cycles with a missed reply %zu, late replies %llu of %llu, worst run of missed "
              "cycles %u, driver-counted misses %llu, loop-counted misses %llu\n",
              n, late_cycles, static_cast<unsigned long long>(late), static_cast<unsigned long long>(replies),
              worstConsecutiveMiss(r, 0, n), static_cast<unsigned long long>(missed),
              static_cast<unsigned long long>(last.counters.missed_replies));
  // A cycle with a miss is the host's doing when the torque thread began it too late or
  // cosmik-simarm was held off the CPU meanwhile (both measured); any other is a defect.
  std::size_t explained = 0, unexplained = 0;
  for (std::size_t i = 0; i < std::min(n, r.telemetry.size()); ++i) {
    bool all = true;
    for (int j = 0; j < kDof; ++j) all = all && r.records[i].fresh[static_cast<std::size_t>(j)];
    if (all) continue;
    if (missExplainedByHost(r, i)) {
      ++explained;
      continue;
    }
    if (unexplained++ >= 20) continue;
    std::string joints;
    for (int j = 0; j < kDof; ++j)
      if (!r.records[i].fresh[static_cast<std::size_t>(j)]) joints += std::to_string(j + 1);
    std::printf("[nominal] cycle %zu: joints %s missed, commands sent %.0f us before the deadline, no host stall\n", i,
                joints.c_str(), 1e-3 * static_cast<double>(r.records[i].slack_ns));
  }
  std::printf("[nominal] cycles with a miss: %zu during a measured host stall (cosmik-simarm held off the CPU %zu "
              "times), %zu without\n",
              explained, r.sim_held_off.size(), unexplained);
  EXPECT_EQ(unexplained, 0u) << "replies missed although neither process was held off the CPU";
  EXPECT_LE(missed - late, 7u) << "every reply missing at its deadline arrived later (but the last cycle's)";
  EXPECT_EQ(last.counters.missed_replies, missed) << "the loop counts what the driver counts";
  EXPECT_GE(replies, 7u * n - 7u) << "every exchange answered by all seven motors";
  if (test::strictTiming()) {  // a robot PC: no host stall is excused
    EXPECT_EQ(late_cycles, 0u) << "cycles with a reply missing at the deadline";
    EXPECT_EQ(missed, 0u) << "driver: replies missed at the deadline";
    EXPECT_EQ(late, 0u) << "driver: replies that came after the deadline";
    EXPECT_EQ(last.counters.missed_replies, 0u) << "loop: missed replies";
  }
  if (!r.fifo) std::printf("[nominal] warning: no SCHED_FIFO\n");
}

TEST(TorqueLoopSimArm, DropRateFaultsAsMissedRepliesAtTheLimit) {
  RowConfig cfg;
  cfg.name = "drop";
  cfg.simarm_flags = {"--drop-rate", "0.2", "--seed", "7"};
  cfg.run_s = 3.0;
  cfg.planner.move_start_s = 0.3;
  const RowResult r = runRowRetryingStalls(cfg);
  COSMIK_SKIP_IF_HOST_STALLED(r);
  ASSERT_TRUE(r.enabled) << r.enable_error;  // enableAll repeats the enable frames
  // 20 % per direction loses 36 % of a motor's replies: up to missed_reply_limit - 1 misses in a
  // row are counted and ridden through (the loop keeps its last finite state); the loop faults
  // with kMissedReplies in the cycle a motor reaches the limit, naming the lowest such joint.
  // The motors report no error, so the driver flags no motor fault.
  const std::uint32_t limit = missLimit();
  const long x = firstConsecutiveMiss(r, limit);
  ASSERT_GE(x, 0);
  const long f = firstIn(r, LoopMode::kFault);
  EXPECT_EQ(f, x) << "fault in the cycle of miss number " << limit << " in a row";
  std::printf("[drop] fault at cycle %ld after %llu counted misses in %zu cycles with a miss\n", f,
              static_cast<unsigned long long>(f > 0 ? r.telemetry[static_cast<std::size_t>(f - 1)].counters.missed_replies : 0),
              cyclesWithMiss(r, 0, static_cast<std::size_t>(std::max(f, 0L))));
  if (f > 0) {
    EXPECT_GT(r.telemetry[static_cast<std::size_t>(f - 1)].counters.missed_replies, 0u);
    EXPECT_GT(cyclesWithMiss(r, 0, static_cast<std::size_t>(f)), 0u) << "misses before the fault were ridden through";
  }
  std::size_t motor_fault_flags = 0;
  for (const ExchangeRecord& e : r.records)
    for (int j = 0; j < kDof; ++j) motor_fault_flags += e.fault[static_cast<std::size_t>(j)] ? 1 : 0;
  EXPECT_EQ(motor_fault_flags, 0u) << "lost frames are not a motor-reported error";
  expectDampingStopThenDisabled(r, f, FaultReason::kMissedReplies, lowestJointAtMiss(r, x, limit));
}

TEST(TorqueLoopSimArm, DeadMotorFailsTheEnableThenFaultsNamingItsJoint) {
  RowConfig cfg;
  cfg.name = "dead";
  cfg.simarm_flags = {"--dead-motor", "3"};  // 1-based: panda_joint3, joint index 2
  cfg.run_s = 3.0;
  // Short: while enableAll waits for joint 3 the enabled motors have no torque command and the
  // arm falls. (That enableAll keeps the answering motors from timing out when it waits longer
  // than their 50 ms communication timeout is asserted in tests/drivers/arm/arm_driver_test.cpp.)
  cfg.enable_timeout = 30ms;
  const RowResult r = runRowRetryingStalls(cfg);
  COSMIK_SKIP_IF_HOST_STALLED(r);
  EXPECT_FALSE(r.enabled);
  EXPECT_NE(r.enable_error.find("no reply from panda_joint3"), std::string::npos) << r.enable_error;
  EXPECT_EQ(r.enable_error.find("panda_joint1"), std::string::npos) << r.enable_error;
  EXPECT_EQ(r.motor[2].replies, 0u);
  std::size_t fresh3 = 0;
  for (const ExchangeRecord& x : r.records) fresh3 += x.fresh[2] ? 1 : 0;
  EXPECT_EQ(fresh3, 0u);
  EXPECT_NE(r.child_output.find("panda_joint3=dead"), std::string::npos) << r.child_output;
  EXPECT_EQ(r.child_output.find("comm-loss"), std::string::npos) << r.child_output;
  // Run anyway (as a daemon that ignored the failed enable would): no complete feedback, so no
  // hold is latched and the loop sends motor-side damping only (no gravity torque for a pose it
  // does not know, no hold of a guessed one) until joint 3 has missed missed_reply_limit replies
  // in a row; then it faults with kMissedReplies naming joint 3, and the damping stop is the same
  // motor-side damping on every joint.
  const std::uint32_t limit = missLimit();
  const long f = firstIn(r, LoopMode::kFault);
  EXPECT_EQ(f, static_cast<long>(limit) - 1);
  EXPECT_EQ(firstConsecutiveMiss(r, limit), f);
  EXPECT_EQ(firstCompleteFeedback(r), -1);
  for (long i = 0; i < f; ++i) {
    EXPECT_EQ(r.telemetry[static_cast<std::size_t>(i)].mode, LoopMode::kHold) << "cycle " << i;
    const TelemetrySample& t = r.telemetry[static_cast<std::size_t>(i)];
    for (int j = 0; j < kDof; ++j)
      EXPECT_DOUBLE_EQ(t.tau_cmd_Nm[j], -pandaGains().kd_Nms_rad[j] * t.v_rad_s[j]) << "cycle " << i;
  }
  std::size_t motor_fault_flags = 0;
  for (const ExchangeRecord& e : r.records)
    for (int j = 0; j < kDof; ++j) motor_fault_flags += e.fault[static_cast<std::size_t>(j)] ? 1 : 0;
  EXPECT_EQ(motor_fault_flags, 0u) << "a silent motor is missing, not reporting an error";
  expectDampingStopThenDisabled(r, f, FaultReason::kMissedReplies, 2);
}

TEST(TorqueLoopSimArm, TrafficStopFaultsAsSilentMotorsNotBusOffOverLoopback) {
  RowConfig cfg;
  cfg.name = "busoff";
  cfg.simarm_flags = {"--bus-off-after", "1"};
  cfg.run_s = 3.0;
  cfg.planner.move_start_s = 0.3;
  const RowResult r = runRowRetryingStalls(cfg);
  COSMIK_SKIP_IF_HOST_STALLED(r);
  ASSERT_TRUE(r.enabled) << r.enable_error;
  EXPECT_NE(r.child_output.find("traffic stopped"), std::string::npos) << r.child_output;
  // The UDP fallback has no error frames, so the bus never reports bus-off: every motor falls
  // silent within one cycle (the stop can come between two of a cycle's commands, which
  // cosmik-simarm answers one by one as they arrive), and the loop faults with kMissedReplies
  // naming the lowest joint of those silent longest. (kBusOff needs SocketCAN or the in-process
  // medium; the torque loop test covers that reaction.)
  std::size_t bus_off = 0, not_ok = 0;
  for (const ExchangeRecord& x : r.records) {
    bus_off += x.bus_off ? 1 : 0;
    not_ok += x.ok ? 0 : 1;
  }
  EXPECT_EQ(bus_off, 0u);
  EXPECT_EQ(not_ok, 0u) << "sending still works; only replies stop";
  const std::uint32_t limit = missLimit();
  const long x = firstConsecutiveMiss(r, limit);
  ASSERT_GE(x, 0);
  const long f = firstIn(r, LoopMode::kFault);
  EXPECT_EQ(f, x);
  ASSERT_GT(f, 0);
  const double t_fault = seconds(r.telemetry[static_cast<std::size_t>(f)].t_ns - r.telemetry.front().t_ns);
  std::printf("[busoff] fault at %.3f s of loop time (traffic stopped 1 s after cosmik-simarm started)\n", t_fault);
  EXPECT_GT(t_fault, 0.5);
  EXPECT_LT(t_fault, 1.05);
  EXPECT_EQ(r.telemetry[static_cast<std::size_t>(f - 1)].mode, LoopMode::kTracking) << "the stop hit a moving arm";
  EXPECT_EQ(r.telemetry[static_cast<std::size_t>(f)].fault_joint, lowestJointAtMiss(r, x, limit));
  std::size_t fresh_after = 0;
  for (std::size_t i = static_cast<std::size_t>(f); i < r.records.size(); ++i)
    for (int j = 0; j < kDof; ++j) fresh_after += r.records[i].fresh[static_cast<std::size_t>(j)] ? 1 : 0;
  EXPECT_EQ(fresh_after, 0u) << "replies after the traffic stopped";
  for (int j = 0; j < kDof; ++j)
    EXPECT_GE(r.records[static_cast<std::size_t>(x)].consecutive_missed[static_cast<std::size_t>(j)] + 1, limit)
        << "joint " << j + 1 << " was still answering a cycle before the fault";
  const int first_silent = lowestJointAtMiss(r, x, limit);
  ASSERT_GE(first_silent, 0);
  expectDampingStopThenDisabled(r, f, FaultReason::kMissedReplies, first_silent);
  for (const TelemetrySample& s : r.telemetry) EXPECT_NE(s.fault_reason, FaultReason::kBusOff);
}

TEST(TorqueLoopSimArm, SilentPlannerStopsTheMovingArmWithinLimitsThenHolds) {
  RowConfig cfg;
  cfg.name = "stale";
  cfg.run_s = 3.5;
  cfg.planner.move_start_s = 0.5;
  cfg.planner.plans_until_s = 1.5;  // 1 s into the 2 s move: at peak velocity
  cfg.planner.beats_until_s = 1.5;
  const RowResult r = runRowRetryingStalls(cfg);
  COSMIK_SKIP_IF_HOST_STALLED(r);
  ASSERT_TRUE(r.enabled) << r.enable_error;
  const TorqueLoopConfig defaults;
  const long tracking = firstIn(r, LoopMode::kTracking);
  ASSERT_GT(tracking, 0);
  const long stopping = firstIn(r, LoopMode::kStopping, static_cast<std::size_t>(tracking));
  ASSERT_GT(stopping, tracking);
  const long hold = firstIn(r, LoopMode::kHold, static_cast<std::size_t>(stopping));
  ASSERT_GT(hold, stopping);
  EXPECT_EQ(firstIn(r, LoopMode::kFault), -1);
  const TelemetrySample& last = r.telemetry.back();
  EXPECT_EQ(last.mode, LoopMode::kHold);
  EXPECT_EQ(last.counters.faults, 0u);
  // Both stopped: the 100 ms heartbeat timeout comes before the 1 s plan horizon runs out. The
  // stop starts in the first cycle more than heartbeat_timeout after the last beat.
  EXPECT_EQ(last.counters.heartbeat_losses, 1u);
  EXPECT_EQ(last.counters.stale_plans, 0u);
  const TelemetrySample& s0 = r.telemetry[static_cast<std::size_t>(stopping)];
  EXPECT_TRUE(s0.events & kEventHeartbeatLost);
  EXPECT_GT(s0.t_ns - r.last_beat_ns, defaults.heartbeat_timeout.count());
  EXPECT_LE(r.telemetry[static_cast<std::size_t>(stopping - 1)].t_ns - r.last_beat_ns, defaults.heartbeat_timeout.count())
      << "the cycle before the stop was within the timeout (cycles skipped after a late wake-up leave no sample)";
  std::size_t wrong_mode = 0;
  for (long i = stopping; i < hold; ++i) wrong_mode += r.telemetry[static_cast<std::size_t>(i)].mode != LoopMode::kStopping;
  for (std::size_t i = static_cast<std::size_t>(hold); i < r.telemetry.size(); ++i)
    wrong_mode += r.telemetry[i].mode != LoopMode::kHold;
  EXPECT_EQ(wrong_mode, 0u) << "tracking, then stopping, then holding until the end";

  // Deceleration: the stop reference within stop_accel_fraction * a_max, the measured arm within
  // a_max over windows of 10 cycles (single cycles carry the 12-bit velocity step / 1 ms of noise)
  // divided by their measured length (a host stall inside the window lengthens it), and the stop
  // no more cycles than the slowest joint needs at that deceleration, plus the one plan stage by
  // which the brake plan's last, softer stage can end later (control::brakePlan), plus 2: the
  // stop advances one period per cycle, so deadlines skipped after a stall lengthen its wall
  // time only.
  double ref_ratio = 0.0, meas_ratio = 0.0, t_stop_bound = 0.0, v_at_stop = 0.0;
  for (int j = 0; j < kDof; ++j) {
    const double v0 = std::abs(r.telemetry[static_cast<std::size_t>(stopping)].v_ref_rad_s[j]);
    v_at_stop = std::max(v_at_stop, v0);
    t_stop_bound = std::max(t_stop_bound, v0 / (defaults.stop_accel_fraction * limits(j).a_max_rad_s2));
  }
  for (long i = stopping; i < hold; ++i)
    for (int j = 0; j < kDof; ++j)
      ref_ratio = std::max(ref_ratio, std::abs(r.telemetry[static_cast<std::size_t>(i)].a_ref_rad_s2[j]) / limits(j).a_max_rad_s2);
  // Each measured velocity is within half a code step of the truth, so a difference is within
  // one step: that much is resolution, not acceleration.
  int meas_joint = -1;
  for (std::size_t i = static_cast<std::size_t>(stopping); i + 10 < std::min(r.telemetry.size(), static_cast<std::size_t>(hold) + 200); ++i)
    for (int j = 0; j < kDof; ++j) {
      const double dv = std::max(0.0, std::abs(r.telemetry[i + 10].v_rad_s[j] - r.telemetry[i].v_rad_s[j]) - quanta(j).v_rad_s);
      const double window_s = seconds(r.telemetry[i + 10].t_ns - r.telemetry[i].t_ns);
      if (dv / window_s / limits(j).a_max_rad_s2 > meas_ratio) {
        meas_ratio = dv / window_s / limits(j).a_max_rad_s2;
        meas_joint = j;
      }
    }
  const double t_stop = seconds(r.telemetry[static_cast<std::size_t>(hold)].t_ns - s0.t_ns);
  const long stop_cycles = hold - stopping;
  const long stop_cycles_bound = static_cast<long>(std::ceil((t_stop_bound + kPlanStage_s) / seconds(kPeriodNs))) + 2;
  std::printf("[stale] stop from %.3f rad/s took %ld cycles (bound %ld), %.3f s, max |a_ref|/a_max %.3f, measured %.3f "
              "(joint %d)\n",
              v_at_stop, stop_cycles, stop_cycles_bound, t_stop, ref_ratio, meas_ratio, meas_joint + 1);
  EXPECT_GT(v_at_stop, 0.15) << "the stop hit the arm near its peak velocity";
  EXPECT_LE(ref_ratio, defaults.stop_accel_fraction + 1e-12);
  EXPECT_LE(meas_ratio, 1.0);
  EXPECT_LE(stop_cycles, stop_cycles_bound);

  // At rest and holding where the stop ended: over the last second, mean |v| below one velocity
  // code step and |q_ref - q| within the hold bound.
  const std::size_t tail = r.telemetry.size() - 1000;
  ASSERT_GT(tail, static_cast<std::size_t>(hold));
  std::size_t moved_ref = 0;
  for (int j = 0; j < kDof; ++j) {
    double mean_v = 0.0, err = 0.0;
    for (std::size_t i = tail; i < r.telemetry.size(); ++i) {
      mean_v += std::abs(r.telemetry[i].v_rad_s[j]) / 1000.0;
      err = std::max(err, std::abs(r.telemetry[i].q_ref_rad[j] - r.telemetry[i].q_rad[j]));
      moved_ref += r.telemetry[i].q_ref_rad[j] != r.telemetry[static_cast<std::size_t>(hold)].q_ref_rad[j];
    }
    EXPECT_LT(mean_v, quanta(j).v_rad_s * 1.01) << "joint " << j + 1;
    EXPECT_LT(err, trackingBound(j, 0.0, 0.0)) << "joint " << j + 1;
  }
  EXPECT_EQ(moved_ref, 0u) << "the hold reference stays where the stop ended";
}

}  // namespace
}  // namespace cosmik::daemon
