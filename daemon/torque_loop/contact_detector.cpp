#include "daemon/torque_loop/contact_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cosmik::daemon {
namespace {

void checkConfig(const ContactDetectorConfig& c, int dof) {
  if (dof < 1 || dof > arm::kMaxJoints)
    throw std::invalid_argument("ContactDetector: the model has " + std::to_string(dof) + " joints, at most " +
                                std::to_string(arm::kMaxJoints) + " supported");
  if (!std::isfinite(c.observer_gain_per_s) || c.observer_gain_per_s <= 0.0)
    throw std::invalid_argument("ContactDetectorConfig::observer_gain_per_s: must be finite and > 0");
  for (int j = 0; j < dof; ++j) {
    const double t = c.threshold_Nm[static_cast<std::size_t>(j)];
    if (!std::isfinite(t) || t <= 0.0)
      throw std::invalid_argument("ContactDetectorConfig::threshold_Nm: joint " + std::to_string(j + 1) +
                                  ": must be finite and > 0");
  }
  if (c.min_cycles_above < 1) throw std::invalid_argument("ContactDetectorConfig::min_cycles_above: must be >= 1");
}

}  // namespace

ContactDetector::ContactDetector(const model::RobotModel& model, const ContactDetectorConfig& config)
    : model_(model), config_(config), rnea_ws_(model.dof()), crba_ws_(model.dof()) {
  const int n = model.dof();
  checkConfig(config_, n);
  for (Eigen::VectorXd* x : {&q_, &v_, &tau_, &n_, &n_prev_, &v_prev_, &v_bar_, &p_, &p_hat_, &dMv_, &zero_, &r_Nm_})
    *x = Eigen::VectorXd::Zero(n);
  for (Eigen::MatrixXd* x : {&M_, &M_prev_, &dM_}) *x = Eigen::MatrixXd::Zero(n, n);
  reset(q_, v_);
}

void ContactDetector::evaluateModel() noexcept {
  model::massMatrix(model_, q_, M_, crba_ws_);
  model::inverseDynamics(model_, q_, v_, zero_, n_, rnea_ws_);
  p_.noalias() = M_ * v_;
}

void ContactDetector::reset(const Eigen::Ref<const Eigen::VectorXd>& q_rad,
                            const Eigen::Ref<const Eigen::VectorXd>& v_rad_s) noexcept {
  if (q_rad.size() != dof() || v_rad_s.size() != dof()) return;
  q_ = q_rad;
  v_ = v_rad_s;
  evaluateModel();
  p_hat_ = p_;
  M_prev_ = M_;
  n_prev_ = n_;
  v_prev_ = v_;
  r_Nm_.setZero();
  run_above_.fill(0);
}

ContactVerdict ContactDetector::update(const Eigen::Ref<const Eigen::VectorXd>& q_rad,
                                       const Eigen::Ref<const Eigen::VectorXd>& v_rad_s,
                                       const Eigen::Ref<const Eigen::VectorXd>& tau_applied_Nm, double dt_s) noexcept {
  const int n = dof();
  if (q_rad.size() != n || v_rad_s.size() != n || tau_applied_Nm.size() != n) return {};
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !q_rad.allFinite() || !v_rad_s.allFinite() || !tau_applied_Nm.allFinite())
    return {};
  q_ = q_rad;
  v_ = v_rad_s;
  tau_ = tau_applied_Nm;
  evaluateModel();

  // int Mdot v over the cycle: the change of M times the mean velocity.
  dM_ = M_ - M_prev_;
  v_bar_ = 0.5 * (v_ + v_prev_);
  dMv_.noalias() = dM_ * v_bar_;
  // p_hat without this cycle's r term (tau - n by the trapezoid rule), then r by backward Euler.
  p_hat_ += (tau_ - 0.5 * (n_ + n_prev_)) * dt_s + dMv_;
  const double k = config_.observer_gain_per_s;
  r_Nm_ = (k / (1.0 + k * dt_s)) * (p_ - p_hat_);
  p_hat_ += r_Nm_ * dt_s;

  M_prev_ = M_;
  n_prev_ = n_;
  v_prev_ = v_;
  return judge();
}

ContactVerdict ContactDetector::judge() noexcept {
  // Per joint, the cycles in a row above its threshold on the same side (+ above, - below): a
  // contact pushes one way; feedback jitter (a reply a cycle late) flips the residual's sign.
  int worst = -1;
  double worst_ratio = 0.0;
  for (int j = 0; j < dof(); ++j) {
    const double threshold = config_.threshold_Nm[static_cast<std::size_t>(j)];
    int& run = run_above_[static_cast<std::size_t>(j)];
    if (r_Nm_[j] > threshold) {
      run = std::min(std::max(run, 0) + 1, config_.min_cycles_above);  // saturated: a held contact never overflows it
    } else if (r_Nm_[j] < -threshold) {
      run = std::max(std::min(run, 0) - 1, -config_.min_cycles_above);
    } else {
      run = 0;
    }
    const double ratio = std::abs(r_Nm_[j]) / threshold;
    if (std::abs(run) >= config_.min_cycles_above && ratio > worst_ratio) {
      worst_ratio = ratio;
      worst = j;
    }
  }
  if (!config_.enabled || worst < 0) return {};
  return {worst, r_Nm_[worst]};
}

}  // namespace cosmik::daemon
