#include "tools/cli/command_sequence.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace cosmik::cli {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("command sequence file " + path + ": " + what + ": " + std::strerror(errno));
}

/// Closes the descriptor (and with it the lock) on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) close(fd);
  }
};

}  // namespace

std::string defaultSequenceFile() {
  std::string base;
  if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg != nullptr && *xdg != '\0') {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    base = std::string(home) + "/.local/state";
  } else {
    base = "/tmp";
  }
  return base + "/cosmik-cli/command_sequence";
}

std::int64_t nextCommandSequence(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  const Fd f{open(path.c_str(), O_RDWR | O_CREAT, 0644)};
  if (f.fd < 0) fail(path, "open");
  if (flock(f.fd, LOCK_EX) != 0) fail(path, "lock");
  char buf[32] = {};
  const ssize_t n = pread(f.fd, buf, sizeof(buf) - 1, 0);
  if (n < 0) fail(path, "read");
  char* end = nullptr;
  const long long last = n == 0 ? 0 : std::strtoll(buf, &end, 10);
  if (n > 0 && (end == buf || last < 0)) {
    errno = EINVAL;
    fail(path, "not a sequence number");
  }
  const std::string next = std::to_string(last + 1) + "\n";
  if (ftruncate(f.fd, 0) != 0 || pwrite(f.fd, next.data(), next.size(), 0) != static_cast<ssize_t>(next.size()))
    fail(path, "write");
  return last + 1;
}

}  // namespace cosmik::cli
