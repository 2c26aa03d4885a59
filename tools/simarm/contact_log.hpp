#pragma once
// cosmik-simarm's --contact-log: the plant's contacts, recorded off the simulation's thread.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "drivers/sim/mujoco_arm.hpp"
#include "rt/spsc_ring.hpp"

namespace cosmik::simarm {

/// The plant's contacts, recorded off the simulation's thread: every step's observer pushes a
/// sample into a wait-free ring while the contact force is non-zero, and a writer thread of
/// normal priority drains it into the CSV and prints the first contact.
class ContactLog {
 public:
  /// One step in contact: plant time [s], contact force on the robot [N], CLOCK_MONOTONIC [ns].
  struct Sample {
    double t_s = 0.0;
    double force_N = 0.0;
    std::int64_t monotonic_ns = 0;
  };

  /// `path` empty: only the first-contact line. Throws std::runtime_error when the file cannot be
  /// opened. Start it before the simulation's thread takes a real-time policy (it inherits it).
  explicit ContactLog(const std::string& path) : ring_(std::make_unique<Ring>()) {
    if (!path.empty()) {
      file_ = std::fopen(path.c_str(), "w");
      if (file_ == nullptr) throw std::runtime_error("--contact-log: cannot write " + path);
      std::fprintf(file_, "t_s,force_N,monotonic_ns\n");
    }
    writer_ = std::thread([this] { writeUntilStopped(); });
  }
  ~ContactLog() { finish(); }
  ContactLog(const ContactLog&) = delete;
  ContactLog& operator=(const ContactLog&) = delete;

  /// MujocoArm::StepObserver: on the simulation's thread, wait-free.
  static void onStep(void* self, const sim::MujocoArm& arm) noexcept {
    const double force_N = arm.contactForce_N();
    if (force_N <= 0.0) return;
    timespec ts{};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    static_cast<void>(static_cast<ContactLog*>(self)->ring_->tryPush(
        {arm.time_s(), force_N, static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec}));
  }

  /// After the simulation has stopped: writes the last samples and closes the file.
  void finish() {
    if (!writer_.joinable()) return;
    stop_.store(true, std::memory_order_relaxed);
    writer_.join();
    if (file_ != nullptr) std::fclose(file_);
    file_ = nullptr;
  }

  /// After finish(): how many samples were written and lost.
  [[nodiscard]] std::string summary() const {
    char force[32];
    std::snprintf(force, sizeof force, "%.1f", max_force_N_.load());
    return "simarm: contact steps " + std::to_string(samples_.load()) + " (lost " + std::to_string(ring_->droppedCount()) +
           "), largest contact force " + force + " N";
  }

 private:
  using Ring = rt::SpscRing<Sample, 1u << 16>;  // 65 s of contact at 1 kHz between drains

  void writeUntilStopped() {
    for (bool last = false; !last;) {
      last = stop_.load(std::memory_order_relaxed);  // one more drain after the stop
      Sample s;
      while (ring_->tryPop(s)) {
        if (samples_.fetch_add(1) == 0) {
          std::printf("simarm: first contact at t = %.3f s (CLOCK_MONOTONIC %lld ns), force %.1f N\n", s.t_s,
                      static_cast<long long>(s.monotonic_ns), s.force_N);
          std::fflush(stdout);
        }
        if (s.force_N > max_force_N_.load()) max_force_N_.store(s.force_N);
        if (file_ != nullptr) std::fprintf(file_, "%.6f,%.3f,%lld\n", s.t_s, s.force_N, static_cast<long long>(s.monotonic_ns));
      }
      if (file_ != nullptr) std::fflush(file_);
      if (!last) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  std::unique_ptr<Ring> ring_;
  std::FILE* file_ = nullptr;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> samples_{0};
  std::atomic<double> max_force_N_{0.0};
  std::thread writer_;
};

}  // namespace cosmik::simarm
