#include "tests/support/child_process.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

namespace cosmik::test {
namespace {

int decode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status); }

int openForWriting(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "open " + path);
  return fd;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

void dieWithParent(pid_t parent) {
  if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
}

ChildProcess::ChildProcess(std::vector<std::string> argv, std::string log_path)
    : ChildProcess(std::move(argv), log_path, log_path) {}

ChildProcess::ChildProcess(std::vector<std::string> argv, std::string log_path, std::string stderr_path,
                           const ChildPlacement& placement)
    : log_path_(std::move(log_path)), stderr_path_(std::move(stderr_path)) {
  // Everything the child touches is built before fork: after it only async-signal-safe calls.
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  sched_param fifo{};
  fifo.sched_priority = placement.fifo_priority;
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  for (int cpu : placement.cpus) CPU_SET(cpu, &cpus);
  const int out_fd = openForWriting(log_path_);
  const int err_fd = stderr_path_ == log_path_ ? out_fd : openForWriting(stderr_path_);
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) throw std::system_error(errno, std::generic_category(), "fork");
  if (pid_ == 0) {
    dieWithParent(parent);
    // Both survive exec; refused, the child runs as the parent does.
    if (placement.fifo_priority > 0) static_cast<void>(::sched_setscheduler(0, SCHED_FIFO, &fifo));
    if (!placement.cpus.empty()) static_cast<void>(::sched_setaffinity(0, sizeof cpus, &cpus));
    ::dup2(out_fd, STDOUT_FILENO);
    ::dup2(err_fd, STDERR_FILENO);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(out_fd);
  if (err_fd != out_fd) ::close(err_fd);
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0 && !exit_) stop(SIGKILL, std::chrono::milliseconds(2000));
}

std::optional<int> ChildProcess::waitFor(std::chrono::milliseconds timeout) {
  if (exit_) return exit_;
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      exit_ = decode(status);
      return exit_;
    }
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

bool ChildProcess::running() { return !waitFor(std::chrono::milliseconds(0)).has_value(); }

int ChildProcess::stop(int signal, std::chrono::milliseconds timeout) {
  if (exit_) return *exit_;
  ::kill(pid_, signal);
  if (const auto code = waitFor(timeout)) return *code;
  ::kill(pid_, SIGKILL);
  int status = 0;
  ::waitpid(pid_, &status, 0);
  exit_ = decode(status);
  return *exit_;
}

std::string ChildProcess::log() const { return readAll(log_path_); }

std::string ChildProcess::stderrLog() const { return readAll(stderr_path_); }

}  // namespace cosmik::test
