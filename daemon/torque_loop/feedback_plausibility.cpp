#include "daemon/torque_loop/feedback_plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cosmik::daemon {
namespace {

constexpr double kNsToS = 1e-9;

bool usable(const arm::JointFeedback& f, int j) {
  const auto s = static_cast<std::size_t>(j);
  return f.fresh[s] && std::isfinite(f.q_rad[s]) && std::isfinite(f.v_rad_s[s]);
}

bool positiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

FeedbackPlausibility::FeedbackPlausibility(const PlausibilityConfig& config, std::span<const double> a_max_rad_s2)
    : config_(config), n_(static_cast<int>(a_max_rad_s2.size())) {
  if (n_ < 1 || n_ > arm::kMaxJoints)
    throw std::invalid_argument("FeedbackPlausibility: " + std::to_string(n_) + " joints, supported 1.." +
                                std::to_string(arm::kMaxJoints));
  for (int j = 0; j < n_; ++j) {
    const double a = a_max_rad_s2[static_cast<std::size_t>(j)];
    if (!positiveFinite(a))
      throw std::invalid_argument("FeedbackPlausibility: joint " + std::to_string(j + 1) + ": a_max must be > 0");
    a_max_[static_cast<std::size_t>(j)] = a;
  }
  if (!positiveFinite(config.jump_tolerance_rad))
    throw std::invalid_argument("FeedbackPlausibility: jump_tolerance_rad must be > 0");
  if (config.jump_timing_slack.count() < 0)
    throw std::invalid_argument("FeedbackPlausibility: jump_timing_slack must be >= 0");
  if (config.frozen_window.count() <= 0) throw std::invalid_argument("FeedbackPlausibility: frozen_window must be > 0");
  if (!positiveFinite(config.frozen_band_rad) || !positiveFinite(config.frozen_min_reference_motion_rad))
    throw std::invalid_argument("FeedbackPlausibility: frozen_band_rad and frozen_min_reference_motion_rad must be > 0");
  // A joint that follows its reference leaves the band before the reference has spanned the threshold.
  if (config.frozen_band_rad >= config.frozen_min_reference_motion_rad)
    throw std::invalid_argument("FeedbackPlausibility: frozen_band_rad must be below frozen_min_reference_motion_rad");
  if (!positiveFinite(config.start_pose_tolerance_rad))
    throw std::invalid_argument("FeedbackPlausibility: start_pose_tolerance_rad must be > 0");
  if (config.expected_start_q_rad)
    for (int j = 0; j < n_; ++j)
      if (!std::isfinite((*config.expected_start_q_rad)[static_cast<std::size_t>(j)]))
        throw std::invalid_argument("FeedbackPlausibility: expected start pose of joint " + std::to_string(j + 1) +
                                    " is not finite");
}

PlausibilityFault FeedbackPlausibility::check(std::int64_t t_ns, const arm::JointFeedback& feedback,
                                              std::span<const double> q_ref_rad) noexcept {
  if (!start_checked_) {
    if (const PlausibilityFault f = checkStartPose(feedback); f.any()) return f;
  }
  for (int j = 0; j < n_; ++j) {
    if (!usable(feedback, j)) continue;
    const auto s = static_cast<std::size_t>(j);
    if (const PlausibilityFault f = checkJump(j, t_ns, feedback.q_rad[s], feedback.v_rad_s[s]); f.any()) return f;
    have_last_[s] = true;
    last_t_ns_[s] = t_ns;
    last_q_[s] = feedback.q_rad[s];
    last_v_[s] = feedback.v_rad_s[s];
  }
  const bool reference = q_ref_rad.size() >= static_cast<std::size_t>(n_);
  for (int j = 0; j < n_; ++j) {
    const auto s = static_cast<std::size_t>(j);
    if (!reference || !std::isfinite(q_ref_rad[s])) {
      in_stretch_[s] = false;
      continue;
    }
    if (!usable(feedback, j)) continue;
    if (const PlausibilityFault f = updateFrozen(j, t_ns, feedback.q_rad[s], q_ref_rad[s]); f.any()) return f;
  }
  return {};
}

void FeedbackPlausibility::reset() noexcept {
  have_last_.fill(false);
  in_stretch_.fill(false);
}

PlausibilityFault FeedbackPlausibility::checkStartPose(const arm::JointFeedback& feedback) noexcept {
  for (int j = 0; j < n_; ++j)
    if (!usable(feedback, j)) return {};  // not complete yet
  start_checked_ = true;
  if (!config_.expected_start_q_rad) return {};
  const std::array<double, arm::kMaxJoints>& expected = *config_.expected_start_q_rad;
  PlausibilityFault worst;
  for (int j = 0; j < n_; ++j) {
    const auto s = static_cast<std::size_t>(j);
    const double off = std::abs(feedback.q_rad[s] - expected[s]);
    if (off > config_.start_pose_tolerance_rad && off > worst.value_rad)
      worst = {FaultReason::kStartPoseMismatch, j, off, config_.start_pose_tolerance_rad};
  }
  return worst;
}

PlausibilityFault FeedbackPlausibility::checkJump(int j, std::int64_t t_ns, double q, double v) const noexcept {
  const auto s = static_cast<std::size_t>(j);
  if (!have_last_[s]) return {};
  const double dt_s = std::max(0.0, static_cast<double>(t_ns - last_t_ns_[s]) * kNsToS);
  const double slack_s = static_cast<double>(config_.jump_timing_slack.count()) * kNsToS;
  const double v_bound = std::max(std::abs(v), std::abs(last_v_[s])) + a_max_[s] * dt_s;
  const double allowed = v_bound * (dt_s + slack_s) + config_.jump_tolerance_rad;
  const double step = std::abs(q - last_q_[s]);
  if (step > allowed) return {FaultReason::kEncoderJump, j, step, allowed};
  return {};
}

PlausibilityFault FeedbackPlausibility::updateFrozen(int j, std::int64_t t_ns, double q, double q_ref) noexcept {
  const auto s = static_cast<std::size_t>(j);
  if (!in_stretch_[s] || std::abs(q - stretch_q_[s]) > config_.frozen_band_rad) {
    // The position moved (or nothing was watched yet): a new stretch begins here.
    in_stretch_[s] = true;
    stretch_t_ns_[s] = t_ns;
    stretch_q_[s] = q;
    ref_min_[s] = ref_max_[s] = q_ref;
    return {};
  }
  ref_min_[s] = std::min(ref_min_[s], q_ref);
  ref_max_[s] = std::max(ref_max_[s], q_ref);
  const double span = ref_max_[s] - ref_min_[s];
  if (t_ns - stretch_t_ns_[s] >= config_.frozen_window.count() && span >= config_.frozen_min_reference_motion_rad)
    return {FaultReason::kEncoderFrozen, j, span, config_.frozen_min_reference_motion_rad};
  return {};
}

}  // namespace cosmik::daemon
