#include "planner/mppi/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "planner/model/kinematics.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"
#include "tests/planner/mppi/critic_references.hpp"

namespace cosmik::mppi {
namespace {

using critics::ControlCost;
using critics::GoalPoseCost;
using critics::JointStateCost;

const model::RobotDescription& panda() {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  return robot;
}

/// One rollout integrated in double from the controls it applied: q[t], v[t] after t stages.
struct Trajectory {
  std::vector<Eigen::VectorXd> q, v, a;
};

class RolloutTest : public ::testing::Test {
 protected:
  static constexpr int kT = 40;
  static constexpr int kBlocks = 3;
  static constexpr float kDt = 0.02f;
  static constexpr double kJointLimitMargin = 0.05;

  void SetUp() override {
    const model::RobotDescription& robot = panda();
    dof_ = robot.model.dof();
    kinematics_ = LaneKinematics(robot.model);
    collisions_.configure(robot.capsules, robot.self_pairs, 4, 4, 4, kT, kDt);
    Scene scene;
    scene.spheres.push_back({Eigen::Vector3d(0.45, 0.1, 0.45), 0.08});
    ASSERT_EQ(collisions_.setScene(scene), "");

    RolloutProblem& p = problem_;
    p.kinematics = &kinematics_;
    const model::Frame& tcp = robot.model.frames.at(static_cast<std::size_t>(robot.tcp_frame));
    p.tcp = LaneKinematics::makeFixedFrame(tcp.body, tcp.X_body_frame);
    p.collisions = &collisions_;
    p.dof = dof_;
    p.horizon = kT;
    p.dt_s = kDt;
    const double q0[] = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
    const double v0[] = {0.4, -0.3, 0.2, 0.5, -0.6, 0.1, 0.8};
    for (int j = 0; j < dof_; ++j) {
      const model::JointLimits& lim = robot.model.joints[j].limits;
      p.q0_rad[j] = static_cast<float>(q0[j]);
      p.v0_rad_s[j] = static_cast<float>(v0[j]);
      p.a_max_rad_s2[j] = static_cast<float>(lim.a_max_rad_s2);
      p.noise_std_rad_s2[j] = 1.5f;
      p.limits.q_min_rad[j] = static_cast<float>(lim.q_min_rad + kJointLimitMargin);
      p.limits.q_max_rad[j] = static_cast<float>(lim.q_max_rad - kJointLimitMargin);
      p.limits.v_max_rad_s[j] = static_cast<float>(0.9 * lim.v_max_rad_s);
    }
    // Joint 0 starts just inside its shrunk upper limit, moving out: the limit critic has work.
    p.q0_rad[0] = p.limits.q_max_rad[0] - 0.01f;
    p.limits.v_weight_s = kDt;
    p.noise_correlation = 0.5f;
    p.safety_margin_m = 0.05f;
    mean_.resize(static_cast<std::size_t>(kT) * dof_);
    for (int t = 0; t < kT; ++t)
      for (int j = 0; j < dof_; ++j) mean_[static_cast<std::size_t>(t) * dof_ + j] = 0.8f * std::sin(0.2f * t + j);
    p.mean_rad_s2 = mean_.data();
    p.noise_key = 0xC0FFEE;

    p.costs = critics::TaskCritics::params(CostWeights{});
    X_goal_ = Eigen::Isometry3d::Identity();
    X_goal_.translation() = Eigen::Vector3d(0.5, 0.2, 0.4);
    X_goal_.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                       Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    critics::GoalPoseF& g = p.costs.of<GoalPoseCost>().goal;
    g.has_orientation = true;
    for (int r = 0; r < 3; ++r) {
      g.p_world_goal[r] = static_cast<float>(X_goal_.translation()[r]);
      for (int c = 0; c < 3; ++c) g.R_world_goal[3 * r + c] = static_cast<float>(X_goal_.linear()(r, c));
    }
    for (int j = 0; j < dof_; ++j) p.costs.of<JointStateCost>().q_ref_rad[j] = static_cast<float>(q0[j] + 0.1);
    // Weights that make every term of the task cost about as large as the goal term, so that a
    // wrong one shows in the sum.
    p.costs.of<JointStateCost>().w_q = 50.f;
    p.costs.of<JointStateCost>().w_v = 5.f;
    p.costs.of<JointStateCost>().w_v_T = 20.f;
    p.costs.of<ControlCost>().w_u = 1.f;

    out_.reset(kBlocks, kT, dof_);
  }

  [[nodiscard]] std::unique_ptr<RolloutWorkspace> workspace() const { return std::make_unique<RolloutWorkspace>(); }

  /// Exact double integrator from the start state through the controls `r` recorded.
  [[nodiscard]] Trajectory integrate(const RolloutBuffers& r, int block, int lane) const {
    Trajectory x;
    Eigen::VectorXd q(dof_), v(dof_), a(dof_);
    for (int j = 0; j < dof_; ++j) {
      q[j] = problem_.q0_rad[j];
      v[j] = problem_.v0_rad_s[j];
    }
    const double dt = problem_.dt_s;
    x.q.push_back(q);
    x.v.push_back(v);
    for (int t = 0; t < r.horizon; ++t) {
      for (int j = 0; j < dof_; ++j) a[j] = r.controlsAt(block, t)[j][lane];
      q += v * dt + 0.5 * a * dt * dt;
      v += a * dt;
      x.q.push_back(q);
      x.v.push_back(v);
      x.a.push_back(a);
    }
    return x;
  }

  [[nodiscard]] Eigen::Isometry3d tcpPose(const Eigen::VectorXd& q) const {
    std::vector<Eigen::Isometry3d> X;
    model::forwardKinematics(panda().model, q, X);
    return model::framePose(panda().model, X, panda().tcp_frame);
  }

  [[nodiscard]] Eigen::VectorXd qRef() const {
    Eigen::VectorXd q_ref(dof_);
    for (int j = 0; j < dof_; ++j) q_ref[j] = problem_.costs.of<JointStateCost>().q_ref_rad[j];
    return q_ref;
  }

  /// Every stage's task cost and limit violation, and the terminal cost, of rollout (block,
  /// lane) against the critics evaluated in double on the independently integrated states.
  /// Returns the worst relative error of the costs.
  [[nodiscard]] double expectCostsAreTheCriticSums(const RolloutBuffers& r, int block, int lane) const {
    const Trajectory x = integrate(r, block, lane);
    const auto& gp = problem_.costs.of<GoalPoseCost>();
    const auto& js = problem_.costs.of<JointStateCost>();
    const auto& cc = problem_.costs.of<ControlCost>();
    Eigen::VectorXd q_min(dof_), q_max(dof_), v_max(dof_);
    for (int j = 0; j < dof_; ++j) {
      q_min[j] = problem_.limits.q_min_rad[j];
      q_max[j] = problem_.limits.q_max_rad[j];
      v_max[j] = problem_.limits.v_max_rad_s[j];
    }
    const Eigen::VectorXd q_ref = qRef();
    const int k = block * kLanes + lane;
    double worst = 0.0;
    for (int t = 0; t < r.horizon; ++t) {
      const Eigen::VectorXd& q = x.q[static_cast<std::size_t>(t) + 1];
      const Eigen::VectorXd& v = x.v[static_cast<std::size_t>(t) + 1];
      const double want = reference::goalPoseCost(X_goal_, true, tcpPose(q), gp.w_pos, gp.w_rot) +
                          reference::jointStateCost(q, v, q_ref, js.w_q, js.w_v) +
                          reference::controlCost(x.a[static_cast<std::size_t>(t)], cc.w_u);
      const std::size_t i = r.stageIndex(k, t);
      worst = std::max(worst, std::abs(r.task_cost[i] - want) / want);
      const double limit = reference::jointLimitViolation(q, v, q_min, q_max, v_max, problem_.limits.v_weight_s);
      EXPECT_NEAR(r.limit_violation[i], limit, 1e-5) << "rollout " << k << ", stage " << t;
    }
    const Eigen::VectorXd& q = x.q.back();
    const double want_T = reference::goalPoseCost(X_goal_, true, tcpPose(q), gp.w_pos_T, gp.w_rot_T) +
                          reference::jointStateCost(q, x.v.back(), q_ref, js.w_q, js.w_v_T);
    return std::max(worst, std::abs(r.terminal_cost[static_cast<std::size_t>(k)] - want_T) / want_T);
  }

  int dof_ = 0;
  LaneKinematics kinematics_;
  CollisionSet collisions_;
  RolloutProblem problem_;
  std::vector<float> mean_;
  RolloutBuffers out_;
  Eigen::Isometry3d X_goal_;
};

/// Block `b` of every per-rollout array of two buffers compared bit for bit.
void expectBlocksIdentical(const RolloutBuffers& x, const RolloutBuffers& y, int b) {
  const std::size_t stage = static_cast<std::size_t>(b) * x.horizon * kLanes, n_stage = x.horizon * kLanes;
  const std::size_t lane = static_cast<std::size_t>(b) * kLanes;
  auto same = [](const float* p, const float* q, std::size_t n) { return std::memcmp(p, q, n * sizeof(float)) == 0; };
  EXPECT_TRUE(same(x.controls.data() + stage * x.dof, y.controls.data() + stage * x.dof, n_stage * x.dof));
  EXPECT_TRUE(same(x.task_cost.data() + stage, y.task_cost.data() + stage, n_stage));
  EXPECT_TRUE(same(x.collision_violation.data() + stage, y.collision_violation.data() + stage, n_stage));
  EXPECT_TRUE(same(x.limit_violation.data() + stage, y.limit_violation.data() + stage, n_stage));
  EXPECT_TRUE(same(x.terminal_cost.data() + lane, y.terminal_cost.data() + lane, kLanes));
  EXPECT_TRUE(same(x.min_clearance.data() + lane, y.min_clearance.data() + lane, kLanes));
  EXPECT_TRUE(same(x.min_self_clearance.data() + lane, y.min_self_clearance.data() + lane, kLanes));
}

TEST_F(RolloutTest, BlockIsDeterministicInProblemAndBlock) {
  const auto ws = workspace();
  for (int b = 0; b < kBlocks; ++b) rolloutBlock(problem_, b, *ws, out_);
  // Again in another order, into other buffers, with the workspace left dirty by other blocks.
  RolloutBuffers again;
  again.reset(kBlocks, kT, dof_);
  for (int b = kBlocks - 1; b >= 0; --b) rolloutBlock(problem_, b, *ws, again);
  for (int b = 0; b < kBlocks; ++b) expectBlocksIdentical(out_, again, b);
  // Different blocks draw different noise.
  EXPECT_NE(out_.controlsAt(1, 0)[0][0], out_.controlsAt(2, 0)[0][0]);
}

TEST_F(RolloutTest, IntegrationIsTheExactDoubleIntegrator) {
  // Only the state terms: stage cost |q - q_ref|^2 + |v|^2, terminal 3 |v|^2. Euler integration
  // (q += v dt) would be off by ~1e-2 relative here, float rounding is ~1e-6.
  critics::TaskCritics::Params& c = problem_.costs;
  c.of<GoalPoseCost>().w_pos = c.of<GoalPoseCost>().w_rot = 0.f;
  c.of<GoalPoseCost>().w_pos_T = c.of<GoalPoseCost>().w_rot_T = 0.f;
  c.of<ControlCost>().w_u = 0.f;
  c.of<JointStateCost>().w_q = 1.f;
  c.of<JointStateCost>().w_v = 1.f;
  c.of<JointStateCost>().w_v_T = 3.f;
  const auto ws = workspace();
  rolloutBlock(problem_, 1, *ws, out_);
  const Eigen::VectorXd q_ref = qRef();
  for (int l = 0; l < kLanes; ++l) {
    const Trajectory x = integrate(out_, 1, l);
    for (int t = 0; t < kT; ++t) {
      const std::size_t s = static_cast<std::size_t>(t) + 1;
      const double want = (x.q[s] - q_ref).squaredNorm() + x.v[s].squaredNorm();
      EXPECT_NEAR(out_.task_cost[out_.stageIndex(kLanes + l, t)], want, 2e-5 * want) << "lane " << l << ", stage " << t;
    }
    const double want_T = (x.q.back() - q_ref).squaredNorm() + 3.0 * x.v.back().squaredNorm();
    EXPECT_NEAR(out_.terminal_cost[static_cast<std::size_t>(kLanes + l)], want_T, 2e-5 * want_T) << "lane " << l;
  }
}

TEST_F(RolloutTest, AccelerationsAreClippedToTheLimit) {
  // Joint 0's mean far above its limit, joint 1's far below, noise on top.
  for (int t = 0; t < kT; ++t) {
    mean_[static_cast<std::size_t>(t) * dof_ + 0] = 3.f * problem_.a_max_rad_s2[0];
    mean_[static_cast<std::size_t>(t) * dof_ + 1] = -3.f * problem_.a_max_rad_s2[1];
  }
  problem_.noise_std_rad_s2[2] = 3.f * problem_.a_max_rad_s2[2];  // often past the limit, both ways
  const auto ws = workspace();
  int clipped_2 = 0, inside_2 = 0;
  for (int b = 0; b < kBlocks; ++b) {
    rolloutBlock(problem_, b, *ws, out_);
    for (int t = 0; t < kT; ++t)
      for (int l = 0; l < kLanes; ++l) {
        const float (*a)[kLanes] = out_.controlsAt(b, t);
        if (!(b == 0 && l == 1)) {  // the brake lane cancels the speed instead
          EXPECT_EQ(a[0][l], problem_.a_max_rad_s2[0]);
          EXPECT_EQ(a[1][l], -problem_.a_max_rad_s2[1]);
        }
        for (int j = 0; j < dof_; ++j) EXPECT_LE(std::abs(a[j][l]), problem_.a_max_rad_s2[j]);
        (std::abs(a[2][l]) == problem_.a_max_rad_s2[2] ? clipped_2 : inside_2)++;
      }
  }
  EXPECT_GT(clipped_2, 100);
  EXPECT_GT(inside_2, 100);
}

TEST_F(RolloutTest, TheMeanLaneHasNoNoise) {
  const auto ws = workspace();
  rolloutBlock(problem_, 0, *ws, out_);
  rolloutBlock(problem_, 1, *ws, out_);
  int differs = 0;
  for (int t = 0; t < kT; ++t)
    for (int j = 0; j < dof_; ++j) {
      const float mu = mean_[static_cast<std::size_t>(t) * dof_ + j];
      ASSERT_LT(std::abs(mu), problem_.a_max_rad_s2[j]);
      EXPECT_EQ(out_.controlsAt(0, t)[j][0], mu) << "stage " << t << ", joint " << j;
      differs += out_.controlsAt(1, t)[j][0] != mu;  // the same lane of another block is sampled
    }
  EXPECT_EQ(differs, kT * dof_);
  // Without the special lanes block 0 lane 0 is an ordinary sample.
  problem_.special_lanes = false;
  rolloutBlock(problem_, 0, *ws, out_);
  EXPECT_NE(out_.controlsAt(0, 0)[0][0], mean_[0]);
}

TEST_F(RolloutTest, TheBrakeLaneStops) {
  const auto ws = workspace();
  rolloutBlock(problem_, 0, *ws, out_);
  const Trajectory x = integrate(out_, 0, 1);
  int saturated = 0;
  for (int t = 0; t < kT; ++t)
    for (int j = 0; j < dof_; ++j) {
      // Cancel the speed within one stage, as far as the limit allows.
      const double amax = problem_.a_max_rad_s2[j];
      const double want = std::clamp(-x.v[static_cast<std::size_t>(t)][j] / kDt, -amax, amax);
      EXPECT_NEAR(x.a[static_cast<std::size_t>(t)][j], want, 1e-3) << "stage " << t << ", joint " << j;
      saturated += std::abs(want) == amax;
    }
  EXPECT_GT(saturated, 0) << "the start speeds take more than one stage to cancel";
  for (int j = 0; j < dof_; ++j) EXPECT_NEAR(x.v.back()[j], 0.0, 1e-5) << "joint " << j;
}

TEST_F(RolloutTest, CostsAreTheCriticSums) {
  const auto ws = workspace();
  for (int b = 0; b < 2; ++b) rolloutBlock(problem_, b, *ws, out_);
  double worst = 0.0, limit_sum = 0.0;
  for (int b = 0; b < 2; ++b)
    for (int l = 0; l < kLanes; ++l) worst = std::max(worst, expectCostsAreTheCriticSums(out_, b, l));
  std::printf("rollout costs vs critics in double: worst relative error %.3g\n", worst);
  EXPECT_LT(worst, 2e-5);
  for (int k = 0; k < 2 * kLanes; ++k)
    for (int t = 0; t < kT; ++t) limit_sum += out_.limit_violation[out_.stageIndex(k, t)];
  EXPECT_GT(limit_sum, 0.0) << "the joint-limit term was exercised";
}

TEST_F(RolloutTest, SequenceEqualsAnIndependentIntegration) {
  // Accelerations beyond the limits at some stages: the sequence is clipped like the samples.
  std::vector<float> a(static_cast<std::size_t>(kT) * dof_);
  for (int t = 0; t < kT; ++t)
    for (int j = 0; j < dof_; ++j)
      a[static_cast<std::size_t>(t) * dof_ + j] = 1.2f * problem_.a_max_rad_s2[j] * std::sin(0.3f * t - j);
  RolloutBuffers seq;
  seq.reset(1, kT, dof_);
  const auto ws = workspace();
  rolloutSequence(problem_, a.data(), 0, *ws, seq);
  int clipped = 0;
  for (int t = 0; t < kT; ++t)
    for (int j = 0; j < dof_; ++j) {
      const float amax = problem_.a_max_rad_s2[j];
      const float want = std::clamp(a[static_cast<std::size_t>(t) * dof_ + j], -amax, amax);
      clipped += want != a[static_cast<std::size_t>(t) * dof_ + j];
      for (int l = 0; l < kLanes; ++l) ASSERT_EQ(seq.controlsAt(0, t)[j][l], want) << "every lane runs the sequence";
    }
  EXPECT_GT(clipped, 0);
  EXPECT_LT(expectCostsAreTheCriticSums(seq, 0, 0), 2e-5);
  for (int l = 1; l < kLanes; ++l) {
    EXPECT_EQ(seq.terminal_cost[static_cast<std::size_t>(l)], seq.terminal_cost[0]);
    EXPECT_EQ(seq.min_clearance[static_cast<std::size_t>(l)], seq.min_clearance[0]);
  }
}

TEST_F(RolloutTest, SequenceOfTheMeanIsTheMeanLane) {
  const auto ws = workspace();
  rolloutBlock(problem_, 0, *ws, out_);
  RolloutBuffers seq;
  seq.reset(1, kT, dof_);
  rolloutSequence(problem_, mean_.data(), 0, *ws, seq);
  for (int t = 0; t < kT; ++t) {
    for (int j = 0; j < dof_; ++j) EXPECT_EQ(seq.controlsAt(0, t)[j][0], out_.controlsAt(0, t)[j][0]);
    const std::size_t i = out_.stageIndex(0, t);
    EXPECT_EQ(seq.task_cost[i], out_.task_cost[i]) << "stage " << t;
    EXPECT_EQ(seq.limit_violation[i], out_.limit_violation[i]) << "stage " << t;
    EXPECT_EQ(seq.collision_violation[i], out_.collision_violation[i]) << "stage " << t;
  }
  EXPECT_EQ(seq.terminal_cost[0], out_.terminal_cost[0]);
}

}  // namespace
}  // namespace cosmik::mppi
