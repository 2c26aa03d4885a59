#pragma once
// l_ee = ||log(T_goal^-1 * T_tcp)||^2_Qee: the SE(3) logarithm (rho, omega) of the TCP pose
// relative to the goal, weighted w_pos * |rho|^2 + w_rot * |omega|^2. A goal without an
// orientation uses the plain position error instead (rho is coupled to the rotation error).
#include "planner/mppi/critics/critic.hpp"
#include "planner/mppi/lane_math.hpp"

namespace cosmik::mppi::critics {

/// Goal pose in float for the lane loops.
struct GoalPoseF {
  float p_world_goal[3] = {0, 0, 0};
  float R_world_goal[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  ///< row-major
  bool has_orientation = false;
};

/// cost[l] += w_pos * |rho|^2 + w_rot * |omega|^2 for each lane.
inline void addGoalPoseCost(const PoseLanes& X_world_tcp, const GoalPoseF& g, float w_pos, float w_rot,
                            float* cost) {
  const float* G = g.R_world_goal;
  if (!g.has_orientation) {
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) {
      const float dx = X_world_tcp.p[0][l] - g.p_world_goal[0];
      const float dy = X_world_tcp.p[1][l] - g.p_world_goal[1];
      const float dz = X_world_tcp.p[2][l] - g.p_world_goal[2];
      cost[l] += w_pos * (dx * dx + dy * dy + dz * dz);
    }
    return;
  }
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    // p_err = R_goal^T (p_tcp - p_goal), E = R_goal^T R_tcp (both in the goal frame).
    const float d[3] = {X_world_tcp.p[0][l] - g.p_world_goal[0], X_world_tcp.p[1][l] - g.p_world_goal[1],
                        X_world_tcp.p[2][l] - g.p_world_goal[2]};
    float pe[3], E[9];
    for (int r = 0; r < 3; ++r) {
      pe[r] = G[r] * d[0] + G[3 + r] * d[1] + G[6 + r] * d[2];
      for (int c = 0; c < 3; ++c)
        E[3 * r + c] = G[r] * X_world_tcp.R[c][l] + G[3 + r] * X_world_tcp.R[3 + c][l] + G[6 + r] * X_world_tcp.R[6 + c][l];
    }
    const float ux = 0.5f * (E[7] - E[5]);
    const float uy = 0.5f * (E[2] - E[6]);
    const float uz = 0.5f * (E[3] - E[1]);
    const float sin_t = lane_math::sqrt(ux * ux + uy * uy + uz * uz);
    const float cos_t = 0.5f * (E[0] + E[4] + E[8] - 1.f);
    const float theta = lane_math::atan2(sin_t, cos_t);
    const float t2 = theta * theta;
    // omega = theta / sin(theta) * u; the ratio tends to 1 + theta^2 / 6.
    const float ratio = sin_t > 1e-4f ? theta / (sin_t > 1e-4f ? sin_t : 1.f) : 1.f + t2 * (1.f / 6.f);
    const float wx = ratio * ux, wy = ratio * uy, wz = ratio * uz;
    // rho = V^-1 p = p - 1/2 w x p + c2 w x (w x p), c2 = (1 - theta sin / (2 (1 - cos))) / theta^2.
    const float one_m_cos = 1.f - cos_t;
    const float c2_exact = (1.f - theta * sin_t / (2.f * (one_m_cos > 1e-12f ? one_m_cos : 1.f))) /
                           (t2 > 1e-12f ? t2 : 1.f);
    const float c2_series = 1.f / 12.f + t2 * (1.f / 720.f + t2 * (1.f / 30240.f));
    const float c2 = theta > 0.05f ? c2_exact : c2_series;
    const float cx = wy * pe[2] - wz * pe[1];
    const float cy = wz * pe[0] - wx * pe[2];
    const float cz = wx * pe[1] - wy * pe[0];
    const float ccx = wy * cz - wz * cy;
    const float ccy = wz * cx - wx * cz;
    const float ccz = wx * cy - wy * cx;
    const float rx = pe[0] - 0.5f * cx + c2 * ccx;
    const float ry = pe[1] - 0.5f * cy + c2 * ccy;
    const float rz = pe[2] - 0.5f * cz + c2 * ccz;
    cost[l] += w_pos * (rx * rx + ry * ry + rz * rz) + w_rot * t2;
  }
}

struct GoalPoseCost {
  /// Defaults; each weight's meaning and unit is its kKeys entry's doc.
  struct Weights {
    double goal_position = 200.0;
    double goal_rotation = 20.0;
    double terminal_goal_position = 1000.0;
    double terminal_goal_rotation = 100.0;
  };
  static constexpr WeightKey<Weights> kKeys[] = {
      {"goal_position", &Weights::goal_position, "Q_ee on the TCP's translation error rho, stage [1/m^2]"},
      {"goal_rotation", &Weights::goal_rotation, "Q_ee on the TCP's rotation error omega, stage [1/rad^2]"},
      {"terminal_goal_position", &Weights::terminal_goal_position,
       "Q_ee on the TCP's translation error rho, terminal [1/m^2]"},
      {"terminal_goal_rotation", &Weights::terminal_goal_rotation,
       "Q_ee on the TCP's rotation error omega, terminal [1/rad^2]"},
  };
  struct Params {
    float w_pos = 0.f;    ///< [1/m^2]
    float w_rot = 0.f;    ///< [1/rad^2]
    float w_pos_T = 0.f;  ///< [1/m^2]
    float w_rot_T = 0.f;  ///< [1/rad^2]
    GoalPoseF goal;       ///< set with each new goal
  };

  [[nodiscard]] static Params params(const Weights& w) {
    Params p;
    p.w_pos = static_cast<float>(w.goal_position);
    p.w_rot = static_cast<float>(w.goal_rotation);
    p.w_pos_T = static_cast<float>(w.terminal_goal_position);
    p.w_rot_T = static_cast<float>(w.terminal_goal_rotation);
    return p;
  }
  static void addStage(const Params& p, const StageLanes& s, float* cost) {
    addGoalPoseCost(*s.X_world_tcp, p.goal, p.w_pos, p.w_rot, cost);
  }
  static void addTerminal(const Params& p, const StageLanes& s, float* cost) {
    addGoalPoseCost(*s.X_world_tcp, p.goal, p.w_pos_T, p.w_rot_T, cost);
  }
};

}  // namespace cosmik::mppi::critics
