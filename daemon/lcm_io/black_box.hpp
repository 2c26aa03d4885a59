#pragma once
// The black box: the last seconds of every torque-loop cycle, kept in a ring by the LCM thread
// (which drains every telemetry sample anyway, so the 1 kHz loop does no extra work) and written
// as an LCM log file (lcm-logger's format: lcm-logplayer replays it, lcm-spy decodes it) when a
// fault or a contact happens. One black_box_cycle_t per cycle on channel COSMIK_BLACK_BOX, the
// event time the cycle's utime.
//
// A capture opens at a trigger cycle (events kEventFault or kEventContact) and closes `tail`
// later, so the reaction is in the file; then the last history + 1 + tail samples go to a writer
// thread and to disk, never blocking the LCM thread. A trigger during the tail joins that capture
// (the log line counts it) instead of extending it or opening another; the next trigger after
// the tail opens a new file, whose history then overlaps the previous one. A capture that closes
// while the writer still holds the one before it (a disk stall) is dropped and logged.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/torque_loop/telemetry_sample.hpp"

namespace cosmik::daemon {

/// `safety: black_box:` of the daemon's config (systemd/cosmikd.yaml documents the keys).
struct BlackBoxConfig {
  bool enabled = true;
  /// Where the files go (absolute: the config reader resolves a relative one against the config
  /// file's directory). Created when the first file is written.
  std::string directory = "/var/lib/cosmik/black_box";
  std::chrono::milliseconds history{2000};  ///< cycles kept before the trigger cycle
  std::chrono::milliseconds tail{500};      ///< cycles recorded after it before the file is written
  int max_files = 20;  ///< black-box files kept in `directory`; the oldest beyond are deleted
};

/// What a BlackBox did since construction.
struct BlackBoxCounters {
  std::uint64_t files_written = 0;
  std::uint64_t captures_dropped = 0;  ///< closed while the writer was still busy
  std::uint64_t write_failures = 0;    ///< the file could not be written (each logged)
};

class BlackBox {
 public:
  /// `period`: the torque loop's, one sample per cycle; history and tail are counted in it.
  /// Enabled, it allocates its buffers (3 x (history + 1 + tail) samples) and starts the writer.
  BlackBox(const BlackBoxConfig& config, std::chrono::nanoseconds period);
  /// Hands an open capture over as it is (flush()), waits for the writer to finish, joins it.
  ~BlackBox();
  BlackBox(const BlackBox&) = delete;
  BlackBox& operator=(const BlackBox&) = delete;

  /// Every drained sample, in order. LCM thread only. Copies the sample into the ring: no
  /// allocation, no disk, no waiting for the writer.
  void record(const TelemetrySample& s) noexcept;
  /// Hands an open capture to the writer before its tail is complete (shutdown). LCM thread only.
  void flush() noexcept;
  /// Waits until every capture handed over is on disk (or has failed). Not the LCM thread's
  /// steady work: shutdown and tests.
  void waitIdle();

  /// Newest file written, "" when none. Any thread.
  [[nodiscard]] std::string lastPath() const;
  [[nodiscard]] BlackBoxCounters counters() const;
  [[nodiscard]] bool enabled() const { return config_.enabled; }

  /// What opened a capture, and what the file needs to say about it.
  struct Capture {
    std::int64_t trigger_cycle = 0;    ///< TelemetrySample::counters.cycles of the trigger
    std::int64_t trigger_t_ns = 0;     ///< its CLOCK_MONOTONIC time. [ns]
    std::int64_t trigger_wall_ns = 0;  ///< the same instant in CLOCK_REALTIME, for the file name. [ns]
    const char* reason = "";           ///< toString(FaultReason), or "contact" for a contact alone
    bool fault = false;                ///< a fault (else a contact without one)
    int joint = -1;                    ///< the fault's joint or the contact's, -1: not joint specific
    int triggers = 1;                  ///< the first one and those during its tail
    bool cut_short = false;            ///< handed over before the tail was complete
    std::size_t samples = 0;           ///< recorded so far: history (up to history + 1 with the trigger), then the tail
  };

 private:
  void openCapture(const TelemetrySample& s) noexcept;
  void handOver(bool cut_short) noexcept;
  void writerMain();

  const BlackBoxConfig config_;
  const std::size_t history_cycles_;
  const std::size_t tail_cycles_;

  // LCM thread only.
  std::vector<TelemetrySample> ring_;  ///< history + 1 + tail samples
  std::size_t next_ = 0;               ///< slot of the next sample
  std::size_t filled_ = 0;             ///< samples in the ring (<= its size)
  bool capturing_ = false;
  std::size_t tail_left_ = 0;          ///< samples still to come before the capture closes
  Capture current_{};

  // Shared with the writer under mutex_. While pending_ready_ is false the writer does not touch
  // pending_, so the LCM thread fills it without the lock.
  mutable std::mutex mutex_;
  std::condition_variable wake_writer_, writer_idle_;
  std::vector<TelemetrySample> pending_;
  Capture pending_capture_{};
  bool pending_ready_ = false;
  bool writing_ = false;
  bool stop_ = false;
  std::string last_path_;
  BlackBoxCounters counters_;

  std::vector<TelemetrySample> working_;  ///< writer thread only (swapped with pending_)
  std::thread writer_;
};

}  // namespace cosmik::daemon
