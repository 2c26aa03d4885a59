#include "tools/simarm/sim_motor_bus.hpp"

#include <linux/can/error.h>

#include <pthread.h>
#include <sched.h>
#include <sys/prctl.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <stdexcept>
#include <thread>
#include <utility>

#include "drivers/motor/damiao_status.hpp"
#include "drivers/motor/motor_side_codec.hpp"
#include "tools/simarm/foreign_traffic.hpp"

namespace cosmik::simarm {

SimMotorBus::SimMotorBus(arm::ArmDriverConfig config, std::vector<std::unique_ptr<can::CanBus>> buses,
                         sim::MujocoArm& plant, SimArmOptions options)
    : config_(std::move(config)), buses_(std::move(buses)), plant_(plant), options_(std::move(options)),
      rng_(options_.seed) {
  arm::validate(config_, "arm");
  const int n = static_cast<int>(config_.motors.size());
  if (buses_.size() != config_.buses.size())
    throw std::invalid_argument("simarm: " + std::to_string(config_.buses.size()) + " buses configured, " +
                                std::to_string(buses_.size()) + " given");
  burst_.resize(buses_.size());
  burst_size_.assign(buses_.size(), 0);
  if (n != plant_.dof())
    throw std::invalid_argument("simarm: " + std::to_string(n) + " motors configured, the plant has " +
                                std::to_string(plant_.dof()) + " joints");
  const auto checkJoint = [n](int j, const char* what) {
    if (j < 0 || j >= n) throw std::invalid_argument(std::string("simarm: ") + what + ": no joint " + std::to_string(j));
  };
  for (int j = 0; j < n; ++j) motors_[static_cast<std::size_t>(j)].config = config_.motors[static_cast<std::size_t>(j)];
  if (options_.dead_motor >= 0) checkJoint(options_.dead_motor, "dead motor");
  for (const auto& [j, code] : options_.fault_codes) {
    checkJoint(j, "fault motor");
    if (code == 0 || code == 1 || code > 0xF)
      throw std::invalid_argument("simarm: fault code " + std::to_string(code) + " is not a Damiao error (2..15)");
  }
  std::array<bool, arm::kMaxJoints> jumps{}, freezes{};
  for (const EncoderJump& e : options_.encoder_jumps) {
    checkJoint(e.joint, "encoder jump");
    if (!(e.at_s >= 0.0) || !std::isfinite(e.offset_rad))
      throw std::invalid_argument("simarm: encoder jump: needs a time >= 0 and a finite offset");
    if (std::exchange(jumps[static_cast<std::size_t>(e.joint)], true))
      throw std::invalid_argument("simarm: encoder jump: joint " + std::to_string(e.joint + 1) + " given twice");
  }
  for (const EncoderFreeze& e : options_.encoder_freezes) {
    checkJoint(e.joint, "encoder freeze");
    if (!(e.at_s >= 0.0)) throw std::invalid_argument("simarm: encoder freeze: needs a time >= 0");
    if (std::exchange(freezes[static_cast<std::size_t>(e.joint)], true))
      throw std::invalid_argument("simarm: encoder freeze: joint " + std::to_string(e.joint + 1) + " given twice");
  }
  const auto since = [](double s) { return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  for (const Push& p : options_.pushes) {
    if (!(p.at_s >= 0.0 && p.duration_s > 0.0 && p.f_world_N.allFinite()))
      throw std::invalid_argument("simarm: push on " + p.body + ": needs a time >= 0, a duration > 0 and a finite force");
    int body = 0;
    try {
      body = plant_.bodyId(p.body);
    } catch (const sim::SimError& e) {
      throw std::invalid_argument(std::string("simarm: push: ") + e.what());
    }
    const PushWindow w{body, p.f_world_N, since(p.at_s), since(p.at_s + p.duration_s)};
    for (const PushWindow& o : pushes_)
      if (o.body == w.body && w.from < o.to && o.from < w.to)
        throw std::invalid_argument("simarm: pushes on " + p.body + " overlap in time");
    pushes_.push_back(w);
  }
  if (!(options_.drop_rate >= 0.0 && options_.drop_rate <= 1.0))
    throw std::invalid_argument("simarm: drop rate must be in [0, 1]");
  if (!(options_.flood_hz >= 0.0 && options_.flood_hz <= 1e6))
    throw std::invalid_argument("simarm: flood rate must be in [0, 1e6] frames/s");
  tau_joint_Nm_ = Eigen::VectorXd::Zero(n);
}

void SimMotorBus::run(std::chrono::nanoseconds duration) {
  const auto dt = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(plant_.timestep_s()));
  const Clock::time_point start = Clock::now();
  step_ = dt;
  plant_time_ = start;
  for (auto& m : motors_) m.last_frame = start;
  if (!options_.faults_on_request) activateFaults(start);
  // The flooding node runs beside the motors until run() returns, however it returns.
  struct FloodNode {
    std::atomic<bool>& over;
    std::thread thread;
    ~FloodNode() {
      over.store(true, std::memory_order_relaxed);
      if (thread.joinable()) thread.join();
    }
  } flood{run_over_, options_.flood_hz > 0.0 ? std::thread([this] { floodUntilStopped(); }) : std::thread()};
  Clock::time_point next = start + dt;
  while (!stop_.load(std::memory_order_relaxed)) {
    serveUntil(next);
    Clock::time_point now = Clock::now();
    if (duration.count() > 0 && now - start >= duration) break;
    if (!faults_active_ && arm_request_.load(std::memory_order_relaxed)) activateFaults(now);
    // A plain load first: the read-modify-write only when a request is there.
    if (held_off_log_request_.load(std::memory_order_relaxed) &&
        held_off_log_request_.exchange(false, std::memory_order_relaxed) && !writeHeldOffLog())
      std::fprintf(stderr, "cosmik-simarm: cannot write the held-off log %s\n", options_.held_off_log_path.c_str());
    if (faults_active_ && !traffic_stopped_.load(std::memory_order_relaxed) && options_.bus_off_after_s >= 0.0 &&
        now - faults_since_ >= std::chrono::duration<double>(options_.bus_off_after_s))
      stopTraffic();
    if (now - next > kHeldOff) logHeldOff(next, now);
    int steps = 0;
    while (now >= next && steps < options_.max_catch_up) {
      // Frames that came in meanwhile are answered before each step, and refresh the motors'
      // communication timeout first: a process held off the CPU must not time its motors out on
      // commands waiting in its socket (a real motor's controller had them in time).
      serveQueued();
      stepPlant(now);
      plant_time_ = next;
      next += dt;
      ++steps;
    }
    if (now >= next) {  // too far behind: restart the grid instead of a long burst of steps
      restarts_.fetch_add(1, std::memory_order_relaxed);
      next = now + dt;
      plant_time_ = now;
    }
  }
}

void SimMotorBus::activateFaults(Clock::time_point now) {
  faults_active_ = true;
  faults_since_ = now;
  flood_on_.store(true, std::memory_order_relaxed);
  if (options_.second_master_after_s >= 0.0)
    next_second_master_ = now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.second_master_after_s));
  if (options_.dead_motor >= 0) motors_[static_cast<std::size_t>(options_.dead_motor)].dead = true;
  for (const auto& [j, code] : options_.fault_codes) motors_[static_cast<std::size_t>(j)].fault_code = code;
  const auto after = [now](double s) { return now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s)); };
  for (const EncoderJump& e : options_.encoder_jumps) {
    Motor& m = motors_[static_cast<std::size_t>(e.joint)];
    m.jump_at = after(e.at_s);
    m.jump_rad = e.offset_rad;
  }
  for (const EncoderFreeze& e : options_.encoder_freezes) motors_[static_cast<std::size_t>(e.joint)].freeze_at = after(e.at_s);
}

void SimMotorBus::serveUntil(Clock::time_point until) {
  for (;;) {
    const Clock::time_point now = Clock::now();
    sendDue(now);
    const Clock::time_point next_foreign = sendSecondMaster(now);
    if (now >= until) return;
    Clock::time_point wait = std::min(until, next_foreign);
    if (pending_count_ > 0) wait = std::min(wait, pending_[pending_head_].due);
    // Several buses are polled in short slices so no bus waits behind another.
    if (buses_.size() > 1) wait = std::min(wait, now + std::chrono::microseconds(100));
    // receive() returns when `max` frames arrived or its deadline passed: wait for one frame
    // only, so a command is answered when it arrives, not when a batch is full or the next plant
    // step is due.
    if (buses_[0]->receive(rx_.data(), 1, wait) == 1) handleFrame(0, rx_[0], Clock::now());
    serveQueued();
  }
}

void SimMotorBus::serveQueued() {
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    const int n = buses_[b]->receive(rx_.data(), static_cast<int>(rx_.size()), Clock::time_point{});
    const Clock::time_point now = Clock::now();
    for (int i = 0; i < n; ++i) handleFrame(static_cast<int>(b), rx_[static_cast<std::size_t>(i)], now);
  }
  sendDue(Clock::now());
}

void SimMotorBus::handleFrame(int bus, const can::CanFrame& f, Clock::time_point now) {
  frames_in_.fetch_add(1, std::memory_order_relaxed);
  if (traffic_stopped_.load(std::memory_order_relaxed)) return;
  if (drop()) {
    dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  for (int j = 0; j < plant_.dof(); ++j) {
    Motor& m = motors_[static_cast<std::size_t>(j)];
    if (m.config.bus != bus || m.config.command_id != f.id || f.len != 8) continue;
    if (m.dead) return;
    m.last_frame = now;
    const std::span<const std::uint8_t> data(f.data.data(), 8);
    if (can::isSpecialFrame(data)) {
      switch (f.data[7]) {
        case 0xFC: m.stats.enabled.store(m.fault_code == 0, std::memory_order_relaxed); break;
        case 0xFD: m.stats.enabled.store(false, std::memory_order_relaxed); break;
        case 0xFE: m.stats.set_zero_frames.fetch_add(1, std::memory_order_relaxed); break;
        default: break;  // clear-error: injected faults persist
      }
    } else if (const auto c = can::decodeMitCommand(data, m.config.ranges)) {
      m.command = *c;
      m.stats.commands.fetch_add(1, std::memory_order_relaxed);
    }
    reply(j, f, now);
    noteAnswerTime(f);
    return;
  }
}

void SimMotorBus::noteAnswerTime(const can::CanFrame& request) {
  // From the kernel's receive time (CLOCK_REALTIME) to the answer having been sent or queued.
  if (request.rx_timestamp.count() <= 0) return;
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  const auto taken = std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec) - request.rx_timestamp;
  if (taken <= kHeldOff) return;
  const Clock::time_point end = Clock::now();
  logHeldOff(end - std::chrono::duration_cast<Clock::duration>(taken), end);
}

void SimMotorBus::reply(int joint, const can::CanFrame& request, Clock::time_point now) {
  Motor& m = motors_[static_cast<std::size_t>(joint)];
  const auto sj = static_cast<Eigen::Index>(joint);
  const double s = m.config.direction * m.config.gear_ratio;
  const double p_motor = s * (reportedPosition(joint, now) - m.config.offset_rad);
  const double v_motor = s * plant_.v()[sj];
  const bool enabled = m.stats.enabled.load(std::memory_order_relaxed);
  const std::uint8_t status =
      m.fault_code != 0 ? m.fault_code : static_cast<std::uint8_t>(enabled ? can::DamiaoStatus::kEnabled : can::DamiaoStatus::kDisabled);
  PendingReply r;
  r.due = faults_active_ ? now + options_.reply_delay : now;
  r.bus = m.config.bus;
  r.frame.id = m.config.reply_id;
  r.frame.extended = m.config.reply_id > can::kMaxStandardId;
  r.frame.fd = request.fd;
  r.frame.brs = request.brs;
  r.frame.len = 8;
  const auto payload = can::encodeDamiaoReply(static_cast<std::uint8_t>(m.config.command_id & 0x0F), status, p_motor,
                                         v_motor, m.tau_motor_Nm, m.config.ranges);
  std::copy(payload.begin(), payload.end(), r.frame.data.begin());
  m.stats.replies.fetch_add(1, std::memory_order_relaxed);
  if (pending_count_ == kMaxPending) {  // overflow: the oldest reply is lost, as in a full mailbox
    pending_head_ = (pending_head_ + 1) % kMaxPending;
    --pending_count_;
    dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  pending_[(pending_head_ + pending_count_) % kMaxPending] = r;
  ++pending_count_;
}

double SimMotorBus::reportedPosition(int joint, Clock::time_point now) {
  Motor& m = motors_[static_cast<std::size_t>(joint)];
  const auto sj = static_cast<Eigen::Index>(joint);
  double q = plant_.q()[sj];
  // Up to max_catch_up steps: beyond them the grid restarts and the plant loses that time.
  const Clock::duration behind = std::min(now - plant_time_, options_.max_catch_up * step_);
  if (behind > step_) q += plant_.v()[sj] * std::chrono::duration<double>(behind).count();
  if (now >= m.jump_at) q += m.jump_rad;
  if (now >= m.freeze_at) {
    if (!m.q_frozen_rad) m.q_frozen_rad = q;
    q = *m.q_frozen_rad;
  }
  return q;
}

void SimMotorBus::sendDue(Clock::time_point now) {
  // The answers due now go out together on each bus (CanBus::sendBurst): the master wakes once
  // for the lot, as it would read them from its controller's receive FIFO.
  while (pending_count_ > 0 && pending_[pending_head_].due <= now) {
    const PendingReply& r = pending_[pending_head_];
    const auto b = static_cast<std::size_t>(r.bus);
    if (traffic_stopped_.load(std::memory_order_relaxed)) {
    } else if (drop()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
    } else {
      if (burst_size_[b] == kBurst) flushBurst(r.bus);
      burst_[b][burst_size_[b]++] = r.frame;
    }
    pending_head_ = (pending_head_ + 1) % kMaxPending;
    --pending_count_;
  }
  for (std::size_t b = 0; b < buses_.size(); ++b) flushBurst(static_cast<int>(b));
}

void SimMotorBus::flushBurst(int bus) {
  const auto b = static_cast<std::size_t>(bus);
  if (burst_size_[b] == 0) return;
  std::array<bool, kBurst> sent{};
  const int n = buses_[b]->sendBurst({burst_[b].data(), burst_size_[b]}, {sent.data(), burst_size_[b]});
  frames_out_.fetch_add(static_cast<std::uint64_t>(n), std::memory_order_relaxed);
  burst_size_[b] = 0;
}

SimMotorBus::Clock::time_point SimMotorBus::sendSecondMaster(Clock::time_point now) {
  if (!faults_active_ || options_.second_master_after_s < 0.0 || traffic_stopped_.load(std::memory_order_relaxed))
    return Clock::time_point::max();
  if (now >= next_second_master_) {
    next_second_master_ = now + kSecondMasterPeriod;
    for (int j = 0; j < plant_.dof(); ++j) {
      const arm::MotorConfig& mc = motors_[static_cast<std::size_t>(j)].config;
      const double p_motor = mc.direction * mc.gear_ratio * (plant_.q()[static_cast<Eigen::Index>(j)] - mc.offset_rad);
      const can::CanFrame f = secondMasterFrame(config_, mc, p_motor);
      if (buses_[static_cast<std::size_t>(mc.bus)]->send(f)) second_master_frames_.fetch_add(1, std::memory_order_relaxed);
      handleFrame(mc.bus, f, now);  // the motor hears it too
    }
    sendDue(now);
  }
  return next_second_master_;
}

void SimMotorBus::floodUntilStopped() {
  // Off the motors' CPUs (when there are others) and at normal priority: see SimArmOptions::flood_hz.
  const sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  prctl(PR_SET_TIMERSLACK, 1UL);  // 50 us sleeps: the default 50 us of slack would halve the rate
  cpu_set_t motors_cpus, others;
  CPU_ZERO(&others);
  if (pthread_getaffinity_np(pthread_self(), sizeof(motors_cpus), &motors_cpus) == 0) {
    for (int cpu = 0; cpu < static_cast<int>(std::thread::hardware_concurrency()) && cpu < CPU_SETSIZE; ++cpu)
      if (!CPU_ISSET(cpu, &motors_cpus)) CPU_SET(cpu, &others);
    if (CPU_COUNT(&others) > 0) pthread_setaffinity_np(pthread_self(), sizeof(others), &others);
  }
  const auto over = [this] { return stop_.load(std::memory_order_relaxed) || run_over_.load(std::memory_order_relaxed); };
  while (!over() && !flood_on_.load(std::memory_order_relaxed)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options_.flood_hz));
  Clock::time_point next = Clock::now();
  for (std::uint64_t k = 0; !over() && !traffic_stopped_.load(std::memory_order_relaxed);) {
    std::this_thread::sleep_until(next);
    // Frames due while this thread slept late go out at once, up to a burst: the rate is kept on
    // average without a storm after a long hold-off.
    const Clock::time_point now = Clock::now();
    for (int burst = 0; next <= now && burst < 64; ++burst, next += period, ++k) {
      const int bus = static_cast<int>(k % buses_.size());
      if (buses_[static_cast<std::size_t>(bus)]->send(floodFrame(config_, bus, k / buses_.size())))
        flood_frames_.fetch_add(1, std::memory_order_relaxed);
    }
    if (next <= now) next = now + period;
  }
}

void SimMotorBus::stepPlant(Clock::time_point now) {
  for (int j = 0; j < plant_.dof(); ++j) {
    Motor& m = motors_[static_cast<std::size_t>(j)];
    const auto sj = static_cast<Eigen::Index>(j);
    if (m.stats.enabled.load(std::memory_order_relaxed) && now - m.last_frame > options_.comm_timeout) {
      m.stats.enabled.store(false, std::memory_order_relaxed);
      m.stats.comm_losses.fetch_add(1, std::memory_order_relaxed);
    }
    double tau_m = 0.0;
    if (m.stats.enabled.load(std::memory_order_relaxed) && m.fault_code == 0) {
      const double s = m.config.direction * m.config.gear_ratio;
      const double q_m = s * (plant_.q()[sj] - m.config.offset_rad);
      const double v_m = s * plant_.v()[sj];
      const can::MitCommand& c = m.command;
      tau_m = c.kp_nm_per_rad * (c.p_des_rad - q_m) + c.kd_nm_s_per_rad * (c.v_des_rad_s - v_m) + c.t_ff_nm;
      tau_m = std::clamp(tau_m, m.config.ranges.t_min_nm, m.config.ranges.t_max_nm);
    }
    m.tau_motor_Nm = tau_m;
    tau_joint_Nm_[sj] = m.config.direction * m.config.gear_ratio * tau_m;
    const bool powered = m.stats.enabled.load(std::memory_order_relaxed) && m.fault_code == 0;
    if (options_.brakes && !powered) {
      if (!m.braked) m.q_brake_rad = plant_.q()[sj];
      m.braked = true;
      // A stiff spring-damper to the engage position, limited to twice the motor's peak torque
      // (a brake slips when overloaded). Gains keep the explicit coupling stable at 1 kHz on
      // the lightest joint.
      constexpr double kBrakeStiffness_Nm_rad = 1000.0, kBrakeDamping_Nms_rad = 20.0;
      const double limit = 2.0 * m.config.gear_ratio * m.config.ranges.t_max_nm;
      tau_joint_Nm_[sj] = std::clamp(kBrakeStiffness_Nm_rad * (m.q_brake_rad - plant_.q()[sj]) -
                                         kBrakeDamping_Nms_rad * plant_.v()[sj], -limit, limit);
    } else {
      m.braked = false;
    }
  }
  if (faults_active_ && !pushes_.empty()) applyPushes(now);
  plant_.step(tau_joint_Nm_);
  steps_.fetch_add(1, std::memory_order_relaxed);
}

void SimMotorBus::applyPushes(Clock::time_point now) {
  const Clock::duration t = now - faults_since_;
  for (PushWindow& p : pushes_) {
    const bool due = t >= p.from && t < p.to;
    if (due == p.on) continue;
    p.on = due;
    plant_.setExternalForceAtOrigin(p.body, due ? p.f_world_N : Eigen::Vector3d::Zero());
    if (due) pushes_begun_.fetch_add(1, std::memory_order_relaxed);
  }
}

void SimMotorBus::stopTraffic() {
  traffic_stopped_.store(true, std::memory_order_relaxed);
  ::can_frame ef{};
  ef.can_id = CAN_ERR_BUSOFF;
  ef.len = CAN_ERR_DLC;
  for (const auto& medium : options_.bus_off_media)
    if (medium) medium->injectErrorFrame(ef);
}

void SimMotorBus::logHeldOff(Clock::time_point from, Clock::time_point to) {
  const auto ns = [](Clock::time_point t) {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  };
  const std::uint64_t n = held_off_.load(std::memory_order_relaxed);
  if (n > 0 && n <= kMaxHeldOffLog) {  // the same time seen twice (several waiting commands): extend
    HeldOff& last = held_off_log_[n - 1];
    const std::int64_t last_end_ns = last.from_ns + last.length_us * 1000;
    if (ns(from) <= last_end_ns) {
      last.length_us = (std::max(last_end_ns, ns(to)) - last.from_ns) / 1000;
      return;
    }
  }
  held_off_.store(n + 1, std::memory_order_relaxed);
  if (n < kMaxHeldOffLog)
    held_off_log_[n] = {ns(from), std::chrono::duration_cast<std::chrono::microseconds>(to - from).count()};
}

std::string SimMotorBus::summary() const {
  std::string s = "simarm: frames in " + std::to_string(framesIn()) + " out " + std::to_string(framesOut()) +
                  " dropped " + std::to_string(framesDropped()) + ", plant steps " + std::to_string(plantSteps()) +
                  " (grid restarts " + std::to_string(gridRestarts()) + ")" +
                  (trafficStopped() ? ", traffic stopped" : "") +
                  (floodFrames() > 0 ? ", flood frames " + std::to_string(floodFrames()) : "") +
                  (secondMasterFrames() > 0 ? ", second-master frames " + std::to_string(secondMasterFrames()) : "") +
                  (pushesBegun() > 0 ? ", pushes " + std::to_string(pushesBegun()) : "") +
                  ", motors:";
  for (int j = 0; j < plant_.dof(); ++j) {
    const Motor& m = motors_[static_cast<std::size_t>(j)];
    s += " " + (m.config.joint.empty() ? std::to_string(j) : m.config.joint) + "=";
    if (m.dead) s += "dead";
    else if (m.fault_code != 0) s += can::damiaoStatusName(m.fault_code);
    else s += m.stats.enabled.load() ? "enabled" : "disabled";
    if (m.stats.comm_losses.load() > 0) s += "(comm-loss x" + std::to_string(m.stats.comm_losses.load()) + ")";
    if (m.stats.set_zero_frames.load() > 0) s += "(set-zero x" + std::to_string(m.stats.set_zero_frames.load()) + ")";
  }
  s += ", q [rad]";
  for (int j = 0; j < plant_.dof(); ++j) {
    char q[24];
    std::snprintf(q, sizeof q, "%s%.4f", j == 0 ? " " : ",", plant_.q()[static_cast<Eigen::Index>(j)]);
    s += q;
  }
  s += ", held off the CPU " + std::to_string(heldOff()) + " times";
  std::int64_t longest_us = 0;
  for (std::size_t k = 0; k < std::min<std::uint64_t>(heldOff(), kMaxHeldOffLog); ++k)
    longest_us = std::max(longest_us, held_off_log_[k].length_us);
  if (heldOff() > 0) s += " (longest " + std::to_string(longest_us) + " us)";
  return s;
}

bool SimMotorBus::writeHeldOffLog() const {
  if (options_.held_off_log_path.empty()) return true;
  const std::string partial = options_.held_off_log_path + ".partial";
  std::FILE* out = std::fopen(partial.c_str(), "w");
  if (out == nullptr) return false;
  for (std::size_t k = 0; k < std::min<std::uint64_t>(heldOff(), kMaxHeldOffLog); ++k)
    std::fprintf(out, "%lld %lld\n", static_cast<long long>(held_off_log_[k].from_ns),
                 static_cast<long long>(held_off_log_[k].length_us));
  const bool written = std::fclose(out) == 0;
  return written && std::rename(partial.c_str(), options_.held_off_log_path.c_str()) == 0;
}

}  // namespace cosmik::simarm
