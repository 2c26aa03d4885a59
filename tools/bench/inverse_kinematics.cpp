#include "tools/bench/inverse_kinematics.hpp"

#include <cmath>
#include <vector>

#include "planner/model/kinematics.hpp"

namespace cosmik::bench {

std::optional<Eigen::VectorXd> solveIk(const model::RobotDescription& robot, const IkTarget& target,
                                       const Eigen::VectorXd& q_seed, int max_iterations) {
  const model::RobotModel& m = robot.model;
  const int n = m.dof();
  Eigen::VectorXd q = q_seed;
  std::vector<Eigen::Isometry3d> X;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  const double lambda2 = 1e-4;
  for (int it = 0; it < max_iterations; ++it) {
    model::forwardKinematics(m, q, X);
    const Eigen::Isometry3d X_tcp = model::framePose(m, X, robot.tcp_frame);
    Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
    e.head<3>() = target.p_world_tcp - X_tcp.translation();
    if (target.R_world_tcp) {
      const Eigen::AngleAxisd aa(target.R_world_tcp->normalized().toRotationMatrix() * X_tcp.linear().transpose());
      e.tail<3>() = aa.angle() * aa.axis();
    }
    if (e.head<3>().norm() < 1e-3 && e.tail<3>().norm() < 1e-3) return q;
    model::frameJacobian(m, X, robot.tcp_frame, J);
    Eigen::MatrixXd Jr = J;
    Eigen::VectorXd er = e;
    if (!target.R_world_tcp) {
      Jr = J.topRows<3>();
      er = e.head<3>();
    }
    const Eigen::MatrixXd JJt = Jr * Jr.transpose() + lambda2 * Eigen::MatrixXd::Identity(Jr.rows(), Jr.rows());
    Eigen::VectorXd dq = Jr.transpose() * JJt.ldlt().solve(er);
    const double step = std::min(1.0, 0.2 / std::max(1e-9, dq.cwiseAbs().maxCoeff()));
    q += step * dq;
    for (int j = 0; j < n; ++j) {
      const auto& lim = m.joints[j].limits;
      q[j] = std::clamp(q[j], lim.q_min_rad + 1e-3, lim.q_max_rad - 1e-3);
    }
  }
  return std::nullopt;
}

}  // namespace cosmik::bench
