#include "planner/mppi/lane_kinematics.hpp"

#include <stdexcept>

#include "planner/mppi/kernel_targets.hpp"
#include "planner/mppi/lane_math.hpp"

namespace cosmik::mppi {
namespace {

void storeRowMajor(const Eigen::Matrix3d& M, float out[9]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out[3 * r + c] = static_cast<float>(M(r, c));
}

Eigen::Matrix3d crossMatrix(const Eigen::Vector3d& w) {
  Eigen::Matrix3d K;
  K << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return K;
}

}  // namespace

LaneKinematics::LaneKinematics(const model::RobotModel& model) : dof_(model.dof()) {
  if (dof_ > kMaxDof) throw std::invalid_argument("LaneKinematics: more than kMaxDof joints");
  for (int j = 0; j < dof_; ++j) {
    const auto& joint = model.joints[j];
    const Eigen::Matrix3d R0 = joint.X_parent_child0.linear();
    const Eigen::Matrix3d K = crossMatrix(joint.axis_child.normalized());
    storeRowMajor(R0, joints_[j].R0);
    storeRowMajor(R0 * K, joints_[j].R0K);
    storeRowMajor(R0 * K * K, joints_[j].R0K2);
    for (int i = 0; i < 3; ++i) joints_[j].p0[i] = static_cast<float>(joint.X_parent_child0.translation()[i]);
  }
}

COSMIK_KERNEL_TARGETS
void LaneKinematics::forward(const float (*q_rad)[kLanes], PoseLanes* X) const {
  PoseLanes& base = X[0];
  for (int i = 0; i < 9; ++i)
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) base.R[i][l] = (i % 4 == 0) ? 1.f : 0.f;
  for (int i = 0; i < 3; ++i)
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) base.p[i][l] = 0.f;

  for (int j = 0; j < dof_; ++j) {
    const JointConstants& c = joints_[j];
    const PoseLanes& P = X[j];
    PoseLanes& C = X[j + 1];
#pragma GCC ivdep
    for (int l = 0; l < kLanes; ++l) {
      float s, co;
      lane_math::sincos(q_rad[j][l], s, co);
      const float omc = 1.f - co;
      float Rl[9];
      for (int i = 0; i < 9; ++i) Rl[i] = c.R0[i] + s * c.R0K[i] + omc * c.R0K2[i];
      for (int r = 0; r < 3; ++r) {
        const float a0 = P.R[3 * r + 0][l], a1 = P.R[3 * r + 1][l], a2 = P.R[3 * r + 2][l];
        C.R[3 * r + 0][l] = a0 * Rl[0] + a1 * Rl[3] + a2 * Rl[6];
        C.R[3 * r + 1][l] = a0 * Rl[1] + a1 * Rl[4] + a2 * Rl[7];
        C.R[3 * r + 2][l] = a0 * Rl[2] + a1 * Rl[5] + a2 * Rl[8];
        C.p[r][l] = P.p[r][l] + a0 * c.p0[0] + a1 * c.p0[1] + a2 * c.p0[2];
      }
    }
  }
}

LaneKinematics::FixedFrame LaneKinematics::makeFixedFrame(int body, const Eigen::Isometry3d& X_body_frame) {
  FixedFrame f;
  f.body = body;
  storeRowMajor(X_body_frame.linear(), f.R);
  for (int i = 0; i < 3; ++i) f.p[i] = static_cast<float>(X_body_frame.translation()[i]);
  return f;
}

COSMIK_KERNEL_TARGETS
void LaneKinematics::framePose(const PoseLanes& B, const FixedFrame& f, PoseLanes& F) {
#pragma GCC ivdep
  for (int l = 0; l < kLanes; ++l) {
    for (int r = 0; r < 3; ++r) {
      const float a0 = B.R[3 * r + 0][l], a1 = B.R[3 * r + 1][l], a2 = B.R[3 * r + 2][l];
      F.R[3 * r + 0][l] = a0 * f.R[0] + a1 * f.R[3] + a2 * f.R[6];
      F.R[3 * r + 1][l] = a0 * f.R[1] + a1 * f.R[4] + a2 * f.R[7];
      F.R[3 * r + 2][l] = a0 * f.R[2] + a1 * f.R[5] + a2 * f.R[8];
      F.p[r][l] = B.p[r][l] + a0 * f.p[0] + a1 * f.p[1] + a2 * f.p[2];
    }
  }
}

}  // namespace cosmik::mppi
