#include "daemon/lcm_io/black_box_cycle.hpp"

#include <algorithm>

#include "cosmik/black_box_cycle_t.hpp"
#include "daemon/lcm_io/status_codes.hpp"

namespace cosmik::daemon {
namespace {

void assignJoints(std::vector<double>& out, const std::array<double, arm::kMaxJoints>& in, int dof) {
  out.assign(in.begin(), in.begin() + dof);
}

}  // namespace

void toBlackBoxCycle(const TelemetrySample& s, black_box_cycle_t& m) {
  const int dof = std::clamp(s.dof, 0, static_cast<int>(arm::kMaxJoints));
  m.utime = s.t_ns / 1000;
  m.cycle = static_cast<std::int64_t>(s.counters.cycles);
  m.mode = static_cast<std::int8_t>(s.mode);
  m.fault_flags = faultFlag(s.fault_reason);
  m.fault_joint = s.fault_joint;
  m.events = static_cast<std::int32_t>(s.events);
  m.n_joints = dof;
  assignJoints(m.q_rad, s.q_rad, dof);
  assignJoints(m.v_rad_s, s.v_rad_s, dof);
  assignJoints(m.tau_measured_Nm, s.tau_measured_Nm, dof);
  assignJoints(m.q_ref_rad, s.q_ref_rad, dof);
  assignJoints(m.v_ref_rad_s, s.v_ref_rad_s, dof);
  assignJoints(m.a_ref_rad_s2, s.a_ref_rad_s2, dof);
  assignJoints(m.tau_commanded_Nm, s.tau_cmd_Nm, dof);
  assignJoints(m.external_torque_Nm, s.safety.external_torque_Nm, dof);
  m.plan_sequence = static_cast<std::int64_t>(s.plan_sequence);
  m.separation_m = lcmSeparation(s.safety.separation_m);
  m.protective_separation_m = s.safety.protective_separation_m;
  m.approach_speed_m_s = s.safety.approach_speed_m_s;
  m.speed_scale = s.safety.speed_scale;
  m.near_person_speed_m_s = s.safety.near_person_speed_m_s;
  m.contact_joint = s.safety.contact_joint;
}

}  // namespace cosmik::daemon
