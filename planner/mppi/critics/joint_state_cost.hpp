#pragma once
// l_x = ||x - x_ref||^2_Qx with x_ref = (q_ref, 0): posture regularisation and speed damping.
#include "planner/mppi/critics/critic.hpp"
#include "planner/mppi/lane_kinematics.hpp"

namespace cosmik::mppi::critics {

/// cost[l] += w_q |q - q_ref|^2 + w_v |v|^2 for each lane.
inline void addJointStateCost(int dof, const float (*q_rad)[kLanes], const float (*v_rad_s)[kLanes],
                              const float* q_ref_rad, float w_q, float w_v, float* cost) {
  for (int j = 0; j < dof; ++j)
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) {
      const float dq = q_rad[j][l] - q_ref_rad[j];
      cost[l] += w_q * dq * dq + w_v * v_rad_s[j][l] * v_rad_s[j][l];
    }
}

struct JointStateCost {
  /// Defaults; each weight's meaning and unit is its kKeys entry's doc.
  struct Weights {
    double joint_position = 0.0;
    double joint_velocity = 0.2;
    double terminal_joint_velocity = 2.0;
  };
  static constexpr WeightKey<Weights> kKeys[] = {
      {"joint_position", &Weights::joint_position, "Q_x on q - q_ref, stage and terminal [1/rad^2]"},
      {"joint_velocity", &Weights::joint_velocity, "Q_x on the joint speeds, stage [s^2/rad^2]"},
      {"terminal_joint_velocity", &Weights::terminal_joint_velocity,
       "Q_x on the joint speeds, terminal [s^2/rad^2]"},
  };
  struct Params {
    float w_q = 0.f;    ///< [1/rad^2]
    float w_v = 0.f;    ///< [s^2/rad^2]
    float w_v_T = 0.f;  ///< [s^2/rad^2]
    float q_ref_rad[kMaxDof] = {};  ///< the posture pulled toward, set per step. [rad]
  };

  [[nodiscard]] static Params params(const Weights& w) {
    Params p;
    p.w_q = static_cast<float>(w.joint_position);
    p.w_v = static_cast<float>(w.joint_velocity);
    p.w_v_T = static_cast<float>(w.terminal_joint_velocity);
    return p;
  }
  static void addStage(const Params& p, const StageLanes& s, float* cost) {
    addJointStateCost(s.dof, s.q_rad, s.v_rad_s, p.q_ref_rad, p.w_q, p.w_v, cost);
  }
  static void addTerminal(const Params& p, const StageLanes& s, float* cost) {
    addJointStateCost(s.dof, s.q_rad, s.v_rad_s, p.q_ref_rad, p.w_q, p.w_v_T, cost);
  }
};

}  // namespace cosmik::mppi::critics
