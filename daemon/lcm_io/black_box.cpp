#include "daemon/lcm_io/black_box.hpp"

#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <lcm/eventlog.h>

#include "cosmik/black_box_cycle_t.hpp"
#include "daemon/lcm_io/black_box_cycle.hpp"
#include "daemon/log/log.hpp"
#include "rt/thread_setup.hpp"

namespace cosmik::daemon {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFilePrefix = "black-box-";
constexpr const char* kFileSuffix = ".lcmlog";

std::int64_t clockNs(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

bool isTrigger(const TelemetrySample& s) noexcept { return (s.events & (kEventFault | kEventContact)) != 0; }

std::size_t cyclesIn(std::chrono::milliseconds span, std::chrono::nanoseconds period) {
  return period.count() > 0 ? static_cast<std::size_t>(std::chrono::nanoseconds(span).count() / period.count()) : 0;
}

/// "20250614T101502.123Z": sorts like the time it names.
std::string utcStamp(std::int64_t wall_ns) {
  const time_t seconds = static_cast<time_t>(wall_ns / 1'000'000'000);
  tm utc{};
  gmtime_r(&seconds, &utc);
  char text[64];
  std::snprintf(text, sizeof text, "%04d%02d%02dT%02d%02d%02d.%03dZ", utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday,
                utc.tm_hour, utc.tm_min, utc.tm_sec, static_cast<int>((wall_ns / 1'000'000) % 1000));
  return text;
}

bool isBlackBoxFile(const fs::path& p) {
  const std::string name = p.filename().string();
  return name.starts_with(kFilePrefix) && name.ends_with(kFileSuffix);
}

/// A free name in `dir` for this capture: black-box-<UTC>-<reason>.lcmlog.
fs::path fileFor(const fs::path& dir, const BlackBox::Capture& c) {
  const std::string stem = kFilePrefix + utcStamp(c.trigger_wall_ns) + "-" + c.reason;
  fs::path p = dir / (stem + kFileSuffix);
  for (int i = 2; fs::exists(p); ++i) p = dir / (stem + "-" + std::to_string(i) + kFileSuffix);
  return p;
}

/// "fault encoder_jump on joint 3" / "contact on joint 5", and the triggers it took in.
std::string describe(const BlackBox::Capture& c) {
  std::string s = c.fault ? std::string("fault ") + c.reason : std::string("contact");
  if (c.joint >= 0) s += " on joint " + std::to_string(c.joint + 1);
  if (c.triggers > 1) s += " (+" + std::to_string(c.triggers - 1) + " more in its tail)";
  return s;
}

/// Cycles the ring lost (telemetry ring overflow): black_box_cycle_t.cycle jumps there.
struct Gaps {
  std::int64_t gaps = 0;
  std::int64_t missing_cycles = 0;
};

/// The lcm-logger file at `path` (written as path.part, synced, then renamed, so a file with the
/// final name is always complete). "" or what failed.
std::string writeLog(const fs::path& path, const std::vector<TelemetrySample>& samples, std::size_t n, Gaps& gaps) {
  const std::string part = path.string() + ".part";
  lcm_eventlog_t* log = lcm_eventlog_create(part.c_str(), "w");
  if (log == nullptr) return "cannot create " + part + ": " + std::strerror(errno);
  black_box_cycle_t m;
  std::vector<std::uint8_t> buf;
  std::string error;
  for (std::size_t i = 0; i < n && error.empty(); ++i) {
    const TelemetrySample& s = samples[i];
    if (i > 0) {
      const auto step = static_cast<std::int64_t>(s.counters.cycles - samples[i - 1].counters.cycles);
      if (step != 1) {
        ++gaps.gaps;
        gaps.missing_cycles += std::max<std::int64_t>(step - 1, 0);
      }
    }
    toBlackBoxCycle(s, m);
    const int size = m.getEncodedSize();
    buf.resize(static_cast<std::size_t>(size));
    if (m.encode(buf.data(), 0, size) != size) {
      error = "cannot encode cycle " + std::to_string(m.cycle);
      break;
    }
    lcm_eventlog_event_t event{};
    event.timestamp = m.utime;
    event.channellen = static_cast<std::int32_t>(std::strlen(kBlackBoxChannel));
    event.datalen = size;
    event.channel = const_cast<char*>(kBlackBoxChannel);
    event.data = buf.data();
    if (lcm_eventlog_write_event(log, &event) != 0) error = "cannot write " + part + ": " + std::strerror(errno);
  }
  // On disk before it gets its name: the reason for the file is often a power cut's prelude.
  if (error.empty() && (std::fflush(log->f) != 0 || fsync(fileno(log->f)) != 0))
    error = "cannot sync " + part + ": " + std::strerror(errno);
  lcm_eventlog_destroy(log);
  std::error_code ec;
  if (error.empty()) {
    fs::rename(part, path, ec);
    if (ec) error = "cannot rename " + part + ": " + ec.message();
  }
  if (!error.empty()) {
    fs::remove(part, ec);
    return error;
  }
  if (const int dir = open(path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    static_cast<void>(fsync(dir));  // the rename itself; best effort
    close(dir);
  }
  return "";
}

/// Deletes the oldest black-box files in `dir` beyond `keep` (their names sort by time).
void prune(const fs::path& dir, int keep) {
  std::error_code ec;
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec))
    if (e.is_regular_file(ec) && isBlackBoxFile(e.path())) files.push_back(e.path());
  if (static_cast<int>(files.size()) <= keep) return;
  std::sort(files.begin(), files.end());
  for (std::size_t i = 0; i + static_cast<std::size_t>(keep) < files.size(); ++i) {
    if (!fs::remove(files[i], ec) && ec)
      logWarning("black box", "cannot delete the old %s: %s", files[i].c_str(), ec.message().c_str());
  }
}

/// Whether files can be created in `dir` or, before it exists, in the nearest parent that does.
std::string checkWritable(const fs::path& dir) {
  std::error_code ec;
  fs::path p = dir;
  while (!p.empty() && !fs::exists(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  if (access(p.c_str(), W_OK | X_OK) != 0) return p.string() + ": " + std::strerror(errno);
  return "";
}

}  // namespace

BlackBox::BlackBox(const BlackBoxConfig& config, std::chrono::nanoseconds period)
    : config_(config), history_cycles_(cyclesIn(config.history, period)), tail_cycles_(cyclesIn(config.tail, period)) {
  if (!config_.enabled) {
    logInfo("black box", "disabled (safety.black_box.enabled): faults and contacts leave no log file");
    return;
  }
  // Value-initialised: every page is touched now (and stays resident under mlockall).
  const std::size_t capacity = history_cycles_ + 1 + tail_cycles_;
  ring_.resize(capacity);
  pending_.resize(capacity);
  working_.resize(capacity);
  if (const std::string e = checkWritable(config_.directory); !e.empty())
    logWarning("black box", "%s is not writable (%s): a fault or a contact will leave no log file", config_.directory.c_str(),
               e.c_str());
  logInfo("black box", "a fault or a contact writes the %.1f s before it and the %.1f s after it to %s (newest %d files kept)",
          std::chrono::duration<double>(config_.history).count(), std::chrono::duration<double>(config_.tail).count(),
          config_.directory.c_str(), config_.max_files);
  writer_ = std::thread([this] { writerMain(); });
}

BlackBox::~BlackBox() {
  if (!writer_.joinable()) return;
  flush();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_writer_.notify_one();
  writer_.join();
}

void BlackBox::record(const TelemetrySample& s) noexcept {
  if (!config_.enabled) return;
  ring_[next_] = s;
  next_ = (next_ + 1) % ring_.size();
  filled_ = std::min(filled_ + 1, ring_.size());
  if (capturing_) {
    ++current_.samples;
    if (isTrigger(s)) ++current_.triggers;
    if (--tail_left_ == 0) handOver(false);
    return;
  }
  if (!isTrigger(s)) return;
  openCapture(s);
  if (tail_left_ == 0) handOver(false);
}

void BlackBox::openCapture(const TelemetrySample& s) noexcept {
  Capture& c = current_;
  c = Capture{};
  c.trigger_cycle = static_cast<std::int64_t>(s.counters.cycles);
  c.trigger_t_ns = s.t_ns;
  c.trigger_wall_ns = s.t_ns + (clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC));
  c.fault = (s.events & kEventFault) != 0;
  c.reason = c.fault ? toString(s.fault_reason) : "contact";
  c.joint = c.fault ? s.fault_joint : s.safety.contact_joint;
  c.samples = std::min(filled_, history_cycles_ + 1);
  capturing_ = true;
  tail_left_ = tail_cycles_;
}

void BlackBox::flush() noexcept {
  if (capturing_) handOver(true);
}

void BlackBox::handOver(bool cut_short) noexcept {
  capturing_ = false;
  current_.cut_short = cut_short;
  bool busy = false;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    busy = pending_ready_;
    if (busy) ++counters_.captures_dropped;
  }
  if (busy) {
    logWarning("black box", "%s at cycle %lld not written: the writer is still busy with the files before it",
               current_.fault ? current_.reason : "contact", static_cast<long long>(current_.trigger_cycle));
    return;
  }
  // The capture's samples oldest first; the writer does not touch pending_ until pending_ready_.
  const std::size_t n = current_.samples;
  const std::size_t first = (next_ + ring_.size() - n) % ring_.size();
  const std::size_t head = std::min(n, ring_.size() - first);
  std::copy_n(ring_.begin() + static_cast<std::ptrdiff_t>(first), head, pending_.begin());
  std::copy_n(ring_.begin(), n - head, pending_.begin() + static_cast<std::ptrdiff_t>(head));
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    pending_capture_ = current_;
    pending_ready_ = true;
  }
  wake_writer_.notify_one();
}

void BlackBox::waitIdle() {
  std::unique_lock<std::mutex> lock(mutex_);
  writer_idle_.wait(lock, [this] { return !pending_ready_ && !writing_; });
}

std::string BlackBox::lastPath() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return last_path_;
}

BlackBoxCounters BlackBox::counters() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return counters_;
}

void BlackBox::writerMain() {
  rt::ThreadConfig tc;
  tc.name = "cosmik-blackbox";  // SCHED_OTHER even when started from a FIFO thread
  static_cast<void>(rt::configureCurrentThread(tc, rt::RealtimePolicy::kIgnore));
  for (;;) {
    Capture c;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_writer_.wait(lock, [this] { return pending_ready_ || stop_; });
      if (!pending_ready_) return;
      std::swap(pending_, working_);
      c = pending_capture_;
      pending_ready_ = false;
      writing_ = true;
    }

    const fs::path dir = config_.directory;
    fs::path path;
    std::string error;
    Gaps gaps;
    try {  // a filesystem error must end this file, not the daemon
      std::error_code ec;
      fs::create_directories(dir, ec);
      if (ec) error = "cannot create " + dir.string() + ": " + ec.message();
      if (error.empty()) {
        path = fileFor(dir, c);
        error = writeLog(path, working_, c.samples, gaps);
      }
      if (error.empty()) prune(dir, config_.max_files);
    } catch (const std::exception& e) {
      error = e.what();
    }
    if (error.empty()) {
      const double before_s = c.samples == 0 ? 0.0 : static_cast<double>(c.trigger_t_ns - working_[0].t_ns) * 1e-9;
      const double after_s = c.samples == 0 ? 0.0 : static_cast<double>(working_[c.samples - 1].t_ns - c.trigger_t_ns) * 1e-9;
      char gap_text[160] = "";
      if (gaps.gaps > 0)
        std::snprintf(gap_text, sizeof gap_text, "; %lld cycles missing in %lld %s (telemetry ring overflow: the cycle numbers jump)",
                      static_cast<long long>(gaps.missing_cycles), static_cast<long long>(gaps.gaps), gaps.gaps == 1 ? "gap" : "gaps");
      logMessage(gaps.gaps > 0 || c.cut_short ? LogLevel::kWarning : LogLevel::kInfo, "black box",
                 "wrote %s: %s at cycle %lld, %zu cycles (%.3f s before, %.3f s after%s)%s", path.c_str(), describe(c).c_str(),
                 static_cast<long long>(c.trigger_cycle), c.samples, before_s, after_s, c.cut_short ? ", tail cut short" : "",
                 gap_text);
    } else {
      logError("black box", "%s at cycle %lld not written: %s", describe(c).c_str(), static_cast<long long>(c.trigger_cycle),
               error.c_str());
    }

    {
      const std::lock_guard<std::mutex> lock(mutex_);
      writing_ = false;
      if (error.empty()) {
        last_path_ = path.string();
        ++counters_.files_written;
      } else {
        ++counters_.write_failures;
      }
    }
    writer_idle_.notify_all();
  }
}

}  // namespace cosmik::daemon
