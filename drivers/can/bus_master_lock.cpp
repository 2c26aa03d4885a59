#include "drivers/can/bus_master_lock.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <iterator>
#include <system_error>
#include <utility>

namespace cosmik::can {
namespace {

// Refused processes that may still ask the holder's identity: their connections wait in the
// holder's queue, which nobody accepts from. Past that, the holder is not named.
constexpr int kCallerQueue = 64;

struct AbstractAddress {
  sockaddr_un addr{};
  socklen_t len = 0;
};

AbstractAddress lockAddress(const std::string& medium) {
  const std::string name = "cosmik-can/" + medium;
  AbstractAddress a;
  if (medium.empty() || name.size() + 1 > sizeof(a.addr.sun_path))
    throw std::invalid_argument("bus master lock: medium name '" + medium + "' empty or too long");
  a.addr.sun_family = AF_UNIX;
  a.addr.sun_path[0] = '\0';  // abstract: no file
  std::memcpy(a.addr.sun_path + 1, name.data(), name.size());
  a.len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  return a;
}

// The pid that listens on `a`, from the kernel (0: unknown).
pid_t holderOf(const AbstractAddress& a) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return 0;
  pid_t pid = 0;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a.addr), a.len) == 0) {
    ucred cred{};
    socklen_t len = sizeof(cred);
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &len) == 0) pid = cred.pid;
  }
  ::close(fd);
  return pid;
}

// "pid 1234 (cosmikd --config /etc/cosmik/cosmikd.yaml)", or just the pid when /proc hides it.
std::string describeProcess(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!cmdline.empty() && cmdline.back() == '\0') cmdline.pop_back();
  for (char& c : cmdline)
    if (c == '\0') c = ' ';
  constexpr std::size_t kMaxChars = 160;
  if (cmdline.size() > kMaxChars) cmdline = cmdline.substr(0, kMaxChars) + "...";
  return "pid " + std::to_string(pid) + (cmdline.empty() ? "" : " (" + cmdline + ")");
}

}  // namespace

BusMasterLock::BusMasterLock(std::string medium) : medium_(std::move(medium)) {
  const AbstractAddress a = lockAddress(medium_);
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "bus master lock " + medium_ + ": socket(AF_UNIX)");
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a.addr), a.len) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    if (err != EADDRINUSE)
      throw std::system_error(err, std::generic_category(), "bus master lock " + medium_ + ": bind");
    const pid_t holder = holderOf(a);
    const std::string who = holder > 0 ? ": " + describeProcess(holder) + " holds its lock"
                                       : " (its lock is held; the holder could not be identified)";
    throw BusLockedError("CAN bus " + medium_ + " already has a master" + who + "; one master per bus, stop that one first",
                         holder);
  }
  if (::listen(fd_, kCallerQueue) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw std::system_error(err, std::generic_category(), "bus master lock " + medium_ + ": listen");
  }
}

BusMasterLock::~BusMasterLock() {
  if (fd_ >= 0) ::close(fd_);
}

BusMasterLock::BusMasterLock(BusMasterLock&& other) noexcept
    : medium_(std::move(other.medium_)), fd_(std::exchange(other.fd_, -1)) {}

BusMasterLock& BusMasterLock::operator=(BusMasterLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    medium_ = std::move(other.medium_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

}  // namespace cosmik::can
