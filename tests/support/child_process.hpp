#pragma once
// A program run by a test as a child process, its stdout and stderr in a log file (or stderr in
// a file of its own): started in the constructor, asked to stop with a signal, and killed in the
// destructor if still running, or by the kernel when the thread that started it ends first (a
// test that crashes leaves no SCHED_FIFO simulated arm spinning on the next tests' CPU).
#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace cosmik::test {

/// In a child just forked from `parent`: asks the kernel to SIGKILL it when the forking thread
/// ends (the setting survives exec), and exits at once when `parent` is already gone.
/// Async-signal-safe, for use between fork and exec.
void dieWithParent(pid_t parent);

/// Where a child runs, set between fork and exec so that the program starts there. Best effort:
/// a refused SCHED_FIFO (no root or CAP_SYS_NICE) leaves it SCHED_OTHER.
struct ChildPlacement {
  int fifo_priority = 0;  ///< SCHED_FIFO priority; 0: the parent's policy
  std::vector<int> cpus;  ///< the CPUs it may run on; empty: the parent's
};

class ChildProcess {
 public:
  /// Starts argv[0] (a path) with its arguments; output goes to `log_path`. Throws on fork failure.
  ChildProcess(std::vector<std::string> argv, std::string log_path);
  /// The same with stderr in `stderr_path`, for tests that parse stdout alone, placed as asked.
  ChildProcess(std::vector<std::string> argv, std::string log_path, std::string stderr_path,
               const ChildPlacement& placement = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }
  /// Sends `signal` (SIGTERM by default) and waits up to `timeout`; SIGKILL after that.
  /// Returns the exit code, or -signal when it died of a signal (also after our SIGKILL).
  int stop(int signal, std::chrono::milliseconds timeout);
  /// Waits up to `timeout` for the child to end by itself; nullopt when it is still running.
  std::optional<int> waitFor(std::chrono::milliseconds timeout);
  [[nodiscard]] bool running();
  /// The log so far (stdout only when stderr has a file of its own).
  [[nodiscard]] std::string log() const;
  [[nodiscard]] const std::string& logPath() const { return log_path_; }
  /// Stderr so far: the whole log unless the constructor was given `stderr_path`.
  [[nodiscard]] std::string stderrLog() const;

 private:
  pid_t pid_ = -1;
  std::optional<int> exit_;
  std::string log_path_;
  std::string stderr_path_;
};

}  // namespace cosmik::test
