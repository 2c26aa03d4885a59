#include "tests/tools/viz/synthetic_log.hpp"

#include <lcm/lcm-cpp.hpp>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "cosmik/human_capsules_t.hpp"
#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/status_t.hpp"

namespace cosmik::test {
namespace {

std::vector<double> armAt(double t_s) { return {0.6 * std::sin(t_s), -0.78, 0.0, -2.36, 0.0, 1.57, 0.78}; }

class Writer {
 public:
  explicit Writer(const std::string& path) : log_(path, "w") {
    if (!log_.good()) throw std::runtime_error("cannot write " + path);
  }
  template <class Msg>
  void write(const char* channel, std::int64_t t_us, const Msg& msg) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    lcm::LogEvent e{};
    e.timestamp = t_us;
    e.channel = channel;
    e.datalen = static_cast<std::int32_t>(bytes.size());
    e.data = bytes.data();
    if (log_.writeEvent(&e) != 0) throw std::runtime_error("writing the log failed");
    ++events_;
  }
  [[nodiscard]] int events() const { return events_; }

 private:
  lcm::LogFile log_;
  int events_ = 0;
};

}  // namespace

int writeSyntheticLog(const std::string& path, const SyntheticLog& log) {
  Writer w(path);
  const int steps = static_cast<int>(log.duration_s * 200.0);  // 5 ms, the robot state's rate
  for (int k = 0; k <= steps; ++k) {
    const double t_s = k * 0.005;
    const std::int64_t t_us = log.start_us + k * 5000;
    robot_state_t s{};
    s.utime = t_us;
    s.sequence = k;
    s.mode = robot_state_t::MODE_TRACKING;
    s.n_joints = 7;
    s.q_rad = armAt(t_s);
    s.v_rad_s.assign(7, 0.0);
    s.v_rad_s[0] = 0.6 * std::cos(t_s);
    s.tau_measured_Nm.assign(7, 0.0);
    s.tau_commanded_Nm.assign(7, 0.0);
    s.speed_scale = 1.0;
    s.separation_m = 0.3;
    s.protective_separation_m = 0.1;
    w.write("COSMIK_ROBOT_STATE", t_us, s);
    if (k % 4 == 0) {
      plan_t p{};
      p.utime = t_us;
      p.sequence = k / 4;
      p.goal_id = 1;
      p.scoring = plan_t::SCORING_CAT;
      p.n_rollouts = 1000;
      p.dt_s = 0.02;
      p.n_stages = 20;
      p.n_joints = 7;
      for (int i = 0; i < p.n_stages; ++i) {
        p.q_rad.push_back(armAt(t_s + i * p.dt_s));
        p.v_rad_s.emplace_back(7, 0.0);
        p.a_rad_s2.emplace_back(7, 0.0);
      }
      p.min_clearance_m = 0.2;
      p.compute_time_s = 0.01;
      p.survival_min = p.survival_mean = p.survival_max = 1.0;
      w.write("COSMIK_PLAN", t_us, p);
      status_t st{};
      st.utime = t_us;
      st.sequence = k / 4;
      st.phase = status_t::PHASE_RUNNING;
      st.mode = robot_state_t::MODE_TRACKING;
      st.goal_id = 1;
      st.goal_state = status_t::GOAL_ACTIVE;
      st.fault_joint = -1;
      st.contact_joint = -1;
      st.separation_m = 0.3;
      st.speed_scale = 1.0;
      st.loop_latency_p99_s = 0.0002;
      w.write("COSMIK_STATUS", t_us, st);
    }
    if (k % 8 == 0) {
      human_capsules_t h{};
      h.utime = t_us - 30'000;  // captured 30 ms before it arrived
      h.source = "cosmik-human";
      h.sequence = k / 8;
      h.frame_id = "world";
      h.n_capsules = 2;
      h.p_a_m = {{1.0, 0.0, 0.9}, {0.8, 0.1, 0.4}};
      h.p_b_m = {{1.0, 0.0, 0.9}, {0.6, 0.05, 0.35}};
      h.radius_m = {0.2, 0.06};
      h.body_part = {human_capsules_t::PART_HEAD, human_capsules_t::PART_FOREARM_RIGHT};
      h.n_position_std = 0;
      w.write("COSMIK_HUMAN_CAPSULES", t_us, h);
    }
  }
  return w.events();
}

}  // namespace cosmik::test
