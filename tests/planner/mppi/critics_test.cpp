// Each critic against its double-precision reference, lane by lane, and the critic list against
// the sum of its members and the `weights.*` keys the configuration files use.
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner/mppi/critics/joint_limit_violation.hpp"
#include "planner/mppi/critics/task_critics.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "tests/planner/mppi/critic_references.hpp"

namespace cosmik::mppi::critics {
namespace {

constexpr int kDof = 7;

/// Random joint states of kLanes rollouts, in float for the critics and in double (the same
/// rounded values) for the references.
struct RandomLanes {
  alignas(64) float q[kMaxDof][kLanes];
  alignas(64) float v[kMaxDof][kLanes];
  alignas(64) float a[kMaxDof][kLanes];
  PoseLanes X_world_tcp{};

  explicit RandomLanes(std::mt19937& rng) {
    std::uniform_real_distribution<float> u(-2.f, 2.f);
    for (int j = 0; j < kMaxDof; ++j)
      for (int l = 0; l < kLanes; ++l) {
        q[j][l] = u(rng);
        v[j][l] = u(rng);
        a[j][l] = 4.f * u(rng);
      }
  }
  [[nodiscard]] StageLanes stage() const { return {kDof, q, v, a, &X_world_tcp}; }
  [[nodiscard]] Eigen::VectorXd column(const float (*x)[kLanes], int l) const {
    Eigen::VectorXd out(kDof);
    for (int j = 0; j < kDof; ++j) out[j] = x[j][l];
    return out;
  }
};

/// Goal and kLanes TCP poses around it, rotated from 1e-5 rad to 2.8 rad (the log is
/// ill-conditioned only at pi).
struct RandomPoses {
  Eigen::Isometry3d X_goal = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> X_tcp = std::vector<Eigen::Isometry3d>(kLanes);

  RandomPoses(std::mt19937& rng, GoalPoseF& goal, PoseLanes& X) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    X_goal.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    X_goal.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    goal.has_orientation = true;
    for (int r = 0; r < 3; ++r) {
      goal.p_world_goal[r] = static_cast<float>(X_goal.translation()[r]);
      for (int c = 0; c < 3; ++c) goal.R_world_goal[3 * r + c] = static_cast<float>(X_goal.linear()(r, c));
    }
    for (int l = 0; l < kLanes; ++l) {
      const double angle = l == 0 ? 1e-5 : (l == 1 ? 0.02 : 2.8 * std::abs(u(rng)));
      const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      Eigen::Isometry3d& X_l = X_tcp[static_cast<std::size_t>(l)];
      X_l = X_goal * Eigen::Translation3d(0.3 * Eigen::Vector3d(u(rng), u(rng), u(rng))) * Eigen::AngleAxisd(angle, axis);
      for (int r = 0; r < 3; ++r) {
        X.p[r][l] = static_cast<float>(X_l.translation()[r]);
        for (int c = 0; c < 3; ++c) X.R[3 * r + c][l] = static_cast<float>(X_l.linear()(r, c));
      }
    }
  }
};

/// cost[l] = offset[l] before the critic adds to it.
void fillOffsets(float* cost, float* offset) {
  for (int l = 0; l < kLanes; ++l) cost[l] = offset[l] = 0.25f * static_cast<float>(l);
}

/// What a critic adds to a stage's cost and to the terminal cost, per lane: it adds onto
/// offsets (a critic adds, never assigns), which are taken off again.
struct Added {
  float stage[kLanes], terminal[kLanes];
};
template <class C>
Added added(const typename C::Params& p, const StageLanes& s) {
  Added a;
  float offset[kLanes];
  fillOffsets(a.stage, offset);
  fillOffsets(a.terminal, offset);
  C::addStage(p, s, a.stage);
  C::addTerminal(p, s, a.terminal);
  for (int l = 0; l < kLanes; ++l) {
    a.stage[l] -= offset[l];
    a.terminal[l] -= offset[l];
  }
  return a;
}

double relativeError(double got, double want) { return std::abs(got - want) / std::max(1e-3, std::abs(want)); }

TEST(GoalPoseCritic, StageAndTerminalUseTheirWeightsAndMatchTheMatrixLogarithm) {
  std::mt19937 rng(5);
  GoalPoseCost::Weights w;
  w.goal_position = 30.0;
  w.goal_rotation = 4.0;
  w.terminal_goal_position = 700.0;
  w.terminal_goal_rotation = 90.0;
  GoalPoseCost::Params p = GoalPoseCost::params(w);
  double worst = 0.0;
  for (int batch = 0; batch < 50; ++batch) {
    RandomLanes s(rng);
    const RandomPoses poses(rng, p.goal, s.X_world_tcp);
    const Added a = added<GoalPoseCost>(p, s.stage());
    for (int l = 0; l < kLanes; ++l) {
      const Eigen::Isometry3d& X = poses.X_tcp[static_cast<std::size_t>(l)];
      const double want_stage = reference::goalPoseCost(poses.X_goal, true, X, 30.0, 4.0);
      const double want_terminal = reference::goalPoseCost(poses.X_goal, true, X, 700.0, 90.0);
      ASSERT_GT(want_stage, 0.0);
      worst = std::max({worst, relativeError(a.stage[l], want_stage), relativeError(a.terminal[l], want_terminal)});
    }
  }
  EXPECT_LT(worst, 2e-3);
}

TEST(GoalPoseCritic, PositionOnlyGoalWeighsTheSquaredDistance) {
  std::mt19937 rng(6);
  GoalPoseCost::Weights w;
  GoalPoseCost::Params p = GoalPoseCost::params(w);
  RandomLanes s(rng);
  const RandomPoses poses(rng, p.goal, s.X_world_tcp);
  p.goal.has_orientation = false;
  const Added a = added<GoalPoseCost>(p, s.stage());
  for (int l = 0; l < kLanes; ++l) {
    const Eigen::Isometry3d& X = poses.X_tcp[static_cast<std::size_t>(l)];
    EXPECT_LT(relativeError(a.stage[l], reference::goalPoseCost(poses.X_goal, false, X, w.goal_position, 0.0)),
              1e-5) << "lane " << l;
    EXPECT_LT(relativeError(a.terminal[l], reference::goalPoseCost(poses.X_goal, false, X, w.terminal_goal_position, 0.0)),
              1e-5) << "lane " << l;
  }
}

TEST(JointStateCritic, MatchesTheWeightedSquaredNorms) {
  std::mt19937 rng(7);
  JointStateCost::Weights w;
  w.joint_position = 3.0;
  w.joint_velocity = 0.5;
  w.terminal_joint_velocity = 8.0;
  JointStateCost::Params p = JointStateCost::params(w);
  Eigen::VectorXd q_ref(kDof);
  for (int j = 0; j < kDof; ++j) q_ref[j] = p.q_ref_rad[j] = 0.1f * static_cast<float>(j) - 0.3f;
  for (int batch = 0; batch < 20; ++batch) {
    const RandomLanes s(rng);
    const Added a = added<JointStateCost>(p, s.stage());
    for (int l = 0; l < kLanes; ++l) {
      const Eigen::VectorXd q = s.column(s.q, l), v = s.column(s.v, l);
      EXPECT_LT(relativeError(a.stage[l], reference::jointStateCost(q, v, q_ref, 3.0, 0.5)), 1e-5);
      EXPECT_LT(relativeError(a.terminal[l], reference::jointStateCost(q, v, q_ref, 3.0, 8.0)), 1e-5);
    }
  }
}

TEST(ControlCritic, WeighsTheSquaredAccelerationAtStagesOnly) {
  std::mt19937 rng(8);
  ControlCost::Weights w;
  w.control = 0.01;
  const ControlCost::Params p = ControlCost::params(w);
  for (int batch = 0; batch < 20; ++batch) {
    const RandomLanes s(rng);
    const Added a = added<ControlCost>(p, s.stage());
    for (int l = 0; l < kLanes; ++l) {
      EXPECT_LT(relativeError(a.stage[l], reference::controlCost(s.column(s.a, l), 0.01)), 1e-5);
      EXPECT_EQ(a.terminal[l], 0.f) << "the final state has no control";
    }
  }
}

TEST(JointLimitViolation, SumsPositionAndWeightedSpeedExcesses) {
  std::mt19937 rng(9);
  JointLimitsF lim;
  Eigen::VectorXd q_min(kDof), q_max(kDof), v_max(kDof);
  for (int j = 0; j < kDof; ++j) {
    q_min[j] = lim.q_min_rad[j] = -1.f - 0.1f * static_cast<float>(j);
    q_max[j] = lim.q_max_rad[j] = 1.f + 0.05f * static_cast<float>(j);
    v_max[j] = lim.v_max_rad_s[j] = 1.5f;
  }
  lim.v_weight_s = 0.02f;
  for (int batch = 0; batch < 20; ++batch) {
    RandomLanes s(rng);
    // Every lane outside somewhere: lane l's joint l % dof beyond a position limit, joint
    // (l + 1) % dof above the speed limit.
    for (int l = 0; l < kLanes; ++l) {
      const int jq = l % kDof, jv = (l + 1) % kDof;
      s.q[jq][l] = (l % 2 ? lim.q_max_rad[jq] : lim.q_min_rad[jq]) + (l % 2 ? 0.3f : -0.2f);
      s.v[jv][l] = (l % 3 ? 1.f : -1.f) * (lim.v_max_rad_s[jv] + 0.5f);
    }
    float violation[kLanes], offset[kLanes];
    fillOffsets(violation, offset);
    addJointLimitViolation(kDof, s.q, s.v, lim, violation);
    for (int l = 0; l < kLanes; ++l) {
      const double want = reference::jointLimitViolation(s.column(s.q, l), s.column(s.v, l), q_min, q_max, v_max, 0.02);
      ASSERT_GT(want, 0.0);
      EXPECT_LT(relativeError(violation[l] - offset[l], want), 1e-5) << "lane " << l;
    }
  }
  // Inside every limit: nothing.
  alignas(64) float q0[kMaxDof][kLanes] = {}, v0[kMaxDof][kLanes] = {};
  float violation[kLanes] = {};
  addJointLimitViolation(kDof, q0, v0, lim, violation);
  for (float x : violation) EXPECT_EQ(x, 0.f);
}

TEST(TaskCritics, AddTheirMembersInListOrder) {
  std::mt19937 rng(10);
  CostWeights w;
  TaskCritics::Params p = TaskCritics::params(w);
  RandomLanes s(rng);
  RandomPoses(rng, p.of<GoalPoseCost>().goal, s.X_world_tcp);
  for (int j = 0; j < kDof; ++j) p.of<JointStateCost>().q_ref_rad[j] = 0.2f;
  float all[kLanes] = {}, terms[kLanes] = {}, all_T[kLanes] = {}, terms_T[kLanes] = {};
  TaskCritics::addStage(p, s.stage(), all);
  TaskCritics::addTerminal(p, s.stage(), all_T);
  GoalPoseCost::addStage(p.of<GoalPoseCost>(), s.stage(), terms);
  JointStateCost::addStage(p.of<JointStateCost>(), s.stage(), terms);
  ControlCost::addStage(p.of<ControlCost>(), s.stage(), terms);
  GoalPoseCost::addTerminal(p.of<GoalPoseCost>(), s.stage(), terms_T);
  JointStateCost::addTerminal(p.of<JointStateCost>(), s.stage(), terms_T);
  for (int l = 0; l < kLanes; ++l) {
    EXPECT_EQ(all[l], terms[l]) << "same float additions in the same order, lane " << l;
    EXPECT_EQ(all_T[l], terms_T[l]) << "lane " << l;
  }
}

TEST(TaskCritics, ParamsAreTheWeightsInFloat) {
  CostWeights w;
  w.goal_position = 1.1;
  w.terminal_goal_rotation = 2.2;
  w.terminal_joint_velocity = 3.3;
  w.control = 4.4;
  const TaskCritics::Params p = TaskCritics::params(w);
  EXPECT_EQ(p.of<GoalPoseCost>().w_pos, 1.1f);
  EXPECT_EQ(p.of<GoalPoseCost>().w_rot, static_cast<float>(GoalPoseCost::Weights{}.goal_rotation));
  EXPECT_EQ(p.of<GoalPoseCost>().w_rot_T, 2.2f);
  EXPECT_EQ(p.of<JointStateCost>().w_v_T, 3.3f);
  EXPECT_EQ(p.of<ControlCost>().w_u, 4.4f);
}

TEST(CostWeightKeys, AreTheConfigurationFilesKeysWithTheirDefaults) {
  // The names systemd/cosmikd.yaml, the README and the scenarios use, in this order.
  const std::vector<std::pair<std::string, double>> expected = {
      {"goal_position", 200.0},       {"goal_rotation", 20.0},         {"terminal_goal_position", 1000.0},
      {"terminal_goal_rotation", 100.0}, {"joint_position", 0.0},      {"joint_velocity", 0.2},
      {"terminal_joint_velocity", 2.0},  {"control", 0.002},           {"collision", 1000.0},
      {"joint_limit", 1000.0}};
  ASSERT_EQ(kCostWeightKeys.size(), expected.size());
  const CostWeights defaults;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(kCostWeightKeys[i].key, expected[i].first);
    EXPECT_EQ(defaults.*kCostWeightKeys[i].member, expected[i].second) << expected[i].first;
    EXPECT_NE(std::string(kCostWeightKeys[i].doc).find('['), std::string::npos) << "a unit in the doc";
  }
  // Each key sets its own member and no other.
  for (std::size_t i = 0; i < expected.size(); ++i) {
    CostWeights w;
    w.*kCostWeightKeys[i].member = -1.0;
    for (std::size_t k = 0; k < expected.size(); ++k)
      EXPECT_EQ(w.*kCostWeightKeys[k].member, k == i ? -1.0 : expected[k].second);
  }
  CostWeights w;
  w.*kCostWeightKeys[7].member = 0.5;
  EXPECT_EQ(w.control, 0.5);
  w.*kCostWeightKeys[9].member = 7.0;
  EXPECT_EQ(w.joint_limit, 7.0);
}

}  // namespace
}  // namespace cosmik::mppi::critics
