// MPPI on a problem where it provably converges: with the goal terms off, no obstacles and the
// limits out of reach, the cost is a convex quadratic in the control sequence (the dynamics are
// linear), and the MPPI update under Gaussian sampling has the unconstrained optimum as its fixed
// point. The optimum is computed independently by least squares, joint by joint.
#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "planner/mppi/mppi_planner.hpp"

namespace cosmik::mppi {
namespace {

struct Quadratic {
  Eigen::MatrixXd H;  // cost = a^T H a - 2 g^T a + c for one joint's acceleration sequence
  Eigen::VectorXd g;
  double c = 0.0;
  double at(const Eigen::VectorXd& a) const { return a.dot(H * a) - 2.0 * g.dot(a) + c; }
};

/// Discounted cost of one joint: sum_t gamma^t (w_q (q_{t+1} - q_ref)^2 + w_v v_{t+1}^2 + w_u a_t^2)
/// + gamma^T (w_q (q_T - q_ref)^2 + w_vT v_T^2), with q_{t+1}, v_{t+1} affine in a (exact ZOH).
Quadratic jointCost(const MppiConfig& c, double q0, double v0, double q_ref) {
  const int T = c.horizon;
  const double dt = c.dt_s, g = c.discount;
  const auto& w = c.weights;
  Quadratic Q{Eigen::MatrixXd::Zero(T, T), Eigen::VectorXd::Zero(T), 0.0};
  auto addSquare = [&](double weight, const Eigen::VectorXd& row, double offset) {
    Q.H += weight * row * row.transpose();
    Q.g -= weight * offset * row;
    Q.c += weight * offset * offset;
  };
  double gt = 1.0;
  for (int t = 0; t < T; ++t) {
    Eigen::VectorXd rq = Eigen::VectorXd::Zero(T), rv = Eigen::VectorXd::Zero(T), ru = Eigen::VectorXd::Zero(T);
    for (int s = 0; s <= t; ++s) {
      rq[s] = dt * dt * ((t - s) + 0.5);
      rv[s] = dt;
    }
    ru[t] = 1.0;
    const double oq = q0 + v0 * (t + 1) * dt - q_ref;
    addSquare(gt * w.joint_position, rq, oq);
    addSquare(gt * w.joint_velocity, rv, v0);
    addSquare(gt * w.control, ru, 0.0);
    if (t == T - 1) {
      addSquare(std::pow(g, T) * w.joint_position, rq, oq);
      addSquare(std::pow(g, T) * w.terminal_joint_velocity, rv, v0);
    }
    gt *= g;
  }
  return Q;
}

class QuadraticConvergence : public ::testing::TestWithParam<Scoring> {};

TEST_P(QuadraticConvergence, MeanConvergesToTheLeastSquaresOptimum) {
  static const model::RobotDescription robot = model::loadRobotDescription(model::defaultRobotYaml());
  MppiConfig c;
  c.scoring = GetParam();
  // The update's own fixed point: smoothing the mean across stages moves it off the optimum.
  c.savgol_half_window = 0;
  c.horizon = 20;
  c.samples = 1000;
  c.weights = CostWeights{};
  c.weights.goal_position = c.weights.goal_rotation = 0.0;
  c.weights.terminal_goal_position = c.weights.terminal_goal_rotation = 0.0;
  c.weights.joint_position = 20.0;
  c.weights.joint_velocity = 1.0;
  c.weights.terminal_joint_velocity = 5.0;
  c.weights.control = 0.01;
  c.noise_std_rad_s2.assign(7, 0.5);
  c.temperature = 1.0;
  MppiPlanner p(robot, c);
  Eigen::VectorXd q0(7), q_ref(7), v0(7);
  q0 << 0.0, -0.6, 0.0, -2.2, 0.0, 1.6, 0.8;
  q_ref = q0 + Eigen::VectorXd::Constant(7, 0.05);
  v0 << 0.1, -0.1, 0.05, 0.0, -0.05, 0.1, 0.0;
  p.setJointReference(q_ref);
  p.setGoal({Eigen::Vector3d::Zero(), std::nullopt});
  // The same start state every step (no time passes, so the mean is not shifted).
  const JointState x{0, q0, v0};
  double gap_closed_worst = 1.0;
  for (int it = 0; it < 300; ++it) p.optimize(x);
  for (int j = 0; j < 7; ++j) {
    const Quadratic Q = jointCost(c, q0[j], v0[j], q_ref[j]);
    const Eigen::VectorXd a_star = Q.H.ldlt().solve(Q.g);
    Eigen::VectorXd a_mppi(c.horizon);
    for (int t = 0; t < c.horizon; ++t) a_mppi[t] = p.mean()[static_cast<std::size_t>(t) * 7 + j];
    const double J0 = Q.at(Eigen::VectorXd::Zero(c.horizon)), Jstar = Q.at(a_star), J = Q.at(a_mppi);
    const double closed = (J0 - J) / (J0 - Jstar);
    std::printf("%s joint %d: cost at zero %.5f, optimum %.5f, MPPI %.5f (%.1f %% of the gap closed)\n",
                toString(GetParam()), j + 1, J0, Jstar, J, 100 * closed);
    gap_closed_worst = std::min(gap_closed_worst, closed);
  }
  // Finite K leaves the mean fluctuating around the fixed point by a few per cent.
  EXPECT_GT(gap_closed_worst, 0.9);
}

INSTANTIATE_TEST_SUITE_P(BothScorers, QuadraticConvergence, ::testing::Values(Scoring::kCat, Scoring::kVanilla),
                         [](const auto& info) { return std::string(toString(info.param)); });

}  // namespace
}  // namespace cosmik::mppi
