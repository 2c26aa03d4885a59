#include "daemon/planner_loop/human_prediction.hpp"

#include <algorithm>

namespace cosmik::daemon {
namespace {

Eigen::Vector3d vec(const std::array<double, 3>& a) { return Eigen::Vector3d::Map(a.data()); }

}  // namespace

HumanMotionPredictor::HumanMotionPredictor(const HumanPredictionConfig& config, double speed_bound_m_s, double max_gap_s)
    : config_(config),
      speed_bound_m_s_(speed_bound_m_s),
      max_gap_s_(max_gap_s),
      ring_(static_cast<std::size_t>(std::max(config.window_frames, kMinFrames))),
      v_a_m_s_(kMaxHumanCapsules, Eigen::Vector3d::Zero()),
      v_b_m_s_(kMaxHumanCapsules, Eigen::Vector3d::Zero()) {}

const HumanFrame& HumanMotionPredictor::frame(int age) const {
  const int size = static_cast<int>(ring_.size());
  return ring_[static_cast<std::size_t>((head_ - age + size) % size)];
}

bool HumanMotionPredictor::sameCapsules(const HumanFrame& a, const HumanFrame& b) const {
  if (a.n != b.n) return false;
  for (int i = 0; i < a.n; ++i)
    if (a.capsules[static_cast<std::size_t>(i)].body_part != b.capsules[static_cast<std::size_t>(i)].body_part) return false;
  return true;
}

void HumanMotionPredictor::observe(const HumanFrame& f) {
  if (count_ > 0) {
    const HumanFrame& newest = frame(0);
    if (f.sequence == newest.sequence && f.capture_ns == newest.capture_ns) return;
    const double gap_s = static_cast<double>(f.capture_ns - newest.capture_ns) * 1e-9;
    // Out of order, too far apart, or another capsule list: the old frames say nothing about this one.
    if (gap_s <= 0.0 || gap_s > max_gap_s_ || !sameCapsules(f, newest)) count_ = 0;
  }
  head_ = (head_ + 1) % static_cast<int>(ring_.size());
  ring_[static_cast<std::size_t>(head_)] = f;
  count_ = std::min(count_ + 1, static_cast<int>(ring_.size()));
  if (count_ < kMinFrames) return;

  // Least-squares slope of each endpoint coordinate over the frames in the fit.
  double t_mean_s = 0.0;
  for (int k = 0; k < count_; ++k) t_mean_s += static_cast<double>(frame(k).capture_ns - f.capture_ns) * 1e-9;
  t_mean_s /= count_;
  double s_tt = 0.0;
  for (int k = 0; k < count_; ++k) {
    const double dt = static_cast<double>(frame(k).capture_ns - f.capture_ns) * 1e-9 - t_mean_s;
    s_tt += dt * dt;
  }
  for (int i = 0; i < f.n; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    Eigen::Vector3d mean_a = Eigen::Vector3d::Zero(), mean_b = Eigen::Vector3d::Zero();
    for (int k = 0; k < count_; ++k) {
      mean_a += vec(frame(k).capsules[idx].p_a_m);
      mean_b += vec(frame(k).capsules[idx].p_b_m);
    }
    mean_a /= count_;
    mean_b /= count_;
    Eigen::Vector3d s_ta = Eigen::Vector3d::Zero(), s_tb = Eigen::Vector3d::Zero();
    for (int k = 0; k < count_; ++k) {
      const double dt = static_cast<double>(frame(k).capture_ns - f.capture_ns) * 1e-9 - t_mean_s;
      s_ta += dt * (vec(frame(k).capsules[idx].p_a_m) - mean_a);
      s_tb += dt * (vec(frame(k).capsules[idx].p_b_m) - mean_b);
    }
    const auto clamp = [&](Eigen::Vector3d v) {
      const double speed = v.norm();
      return speed > speed_bound_m_s_ ? Eigen::Vector3d(v * (speed_bound_m_s_ / speed)) : v;
    };
    v_a_m_s_[idx] = clamp(s_ta / s_tt);
    v_b_m_s_[idx] = clamp(s_tb / s_tt);
  }
}

bool HumanMotionPredictor::velocity(int i, Eigen::Vector3d& v_a_m_s, Eigen::Vector3d& v_b_m_s) const {
  if (count_ < kMinFrames || i < 0 || i >= frame(0).n) return false;
  v_a_m_s = v_a_m_s_[static_cast<std::size_t>(i)];
  v_b_m_s = v_b_m_s_[static_cast<std::size_t>(i)];
  return true;
}

bool HumanMotionPredictor::moving(std::size_t i) const {
  return std::max(v_a_m_s_[i].norm(), v_b_m_s_[i].norm()) >= config_.min_speed_m_s;
}

int HumanMotionPredictor::appendPredicted(int first_index, std::vector<mppi::MovingCapsule>& out) const {
  if (!predicting()) return 0;
  int appended = 0;
  for (int i = 0; i < frame(0).n; ++i) {
    const auto idx = static_cast<std::size_t>(i);
    if (moving(idx)) {
      out.push_back({first_index + i, v_a_m_s_[idx], v_b_m_s_[idx], config_.radius_growth_m_s});
    } else if (config_.rest_radius_growth_m_s > 0.0) {
      out.push_back({first_index + i, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), config_.rest_radius_growth_m_s});
    } else {
      continue;
    }
    ++appended;
  }
  return appended;
}

}  // namespace cosmik::daemon
