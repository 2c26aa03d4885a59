#pragma once
// The critics recomputed in double with Eigen, independently of the float lane kernels: the
// references of critics_test and rollout_test.
#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <unsupported/Eigen/MatrixFunctions>

namespace cosmik::mppi::reference {

/// w_pos |rho|^2 + w_rot |omega|^2 of the SE(3) log of X_goal^-1 X_tcp (general matrix log);
/// without an orientation, w_pos times the squared distance.
inline double goalPoseCost(const Eigen::Isometry3d& X_goal, bool has_orientation, const Eigen::Isometry3d& X_tcp,
                           double w_pos, double w_rot) {
  if (!has_orientation) return w_pos * (X_tcp.translation() - X_goal.translation()).squaredNorm();
  const Eigen::Matrix4d L = (X_goal.inverse() * X_tcp).matrix().log();
  const Eigen::Vector3d rho = L.block<3, 1>(0, 3);
  const Eigen::Vector3d omega(L(2, 1), L(0, 2), L(1, 0));
  return w_pos * rho.squaredNorm() + w_rot * omega.squaredNorm();
}

/// w_q |q - q_ref|^2 + w_v |v|^2.
inline double jointStateCost(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_ref,
                             double w_q, double w_v) {
  return w_q * (q - q_ref).squaredNorm() + w_v * v.squaredNorm();
}

/// w_u |a|^2.
inline double controlCost(const Eigen::VectorXd& a, double w_u) { return w_u * a.squaredNorm(); }

/// Sum over joints of the distance outside [q_min, q_max] plus v_weight times the speed above v_max.
inline double jointLimitViolation(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_min,
                                  const Eigen::VectorXd& q_max, const Eigen::VectorXd& v_max, double v_weight) {
  double sum = 0.0;
  for (Eigen::Index j = 0; j < q.size(); ++j)
    sum += std::max(q[j] - q_max[j], 0.0) + std::max(q_min[j] - q[j], 0.0) +
           v_weight * std::max(std::abs(v[j]) - v_max[j], 0.0);
  return sum;
}

}  // namespace cosmik::mppi::reference
