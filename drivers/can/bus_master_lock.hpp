#pragma once
// One master per CAN bus. A BusMasterLock is an abstract AF_UNIX socket "\0cosmik-can/<medium>"
// bound (and listening) for the lock's life; a second bind of the name fails. Abstract names
// live in the network namespace, like the CAN interface itself; the kernel releases them when
// the process dies, however it dies; no file is needed (the unit has ProtectSystem=strict and
// PrivateTmp, which would give each instance its own /tmp anyway). Because the holder listens,
// a refused process can connect and ask the kernel who holds it (SO_PEERCRED), and name it.
// Taken by whatever drives the motors (ArmDriver); the other end of the bus (the motors,
// cosmik-simarm) takes none.

#include <sys/types.h>

#include <stdexcept>
#include <string>

namespace cosmik::can {

/// The lock is held by someone else: what() names the medium and, when the kernel tells, the
/// holder (pid and command line).
class BusLockedError : public std::runtime_error {
 public:
  BusLockedError(const std::string& what, pid_t holder_pid) : std::runtime_error(what), holder_pid_(holder_pid) {}
  /// 0 when the holder could not be found (another PID namespace, or its queue of callers full).
  [[nodiscard]] pid_t holderPid() const { return holder_pid_; }

 private:
  pid_t holder_pid_;
};

class BusMasterLock {
 public:
  /// Takes the lock of `medium` ("can0", "loopback:cosmik-arm"). Throws BusLockedError when it is
  /// held (also by this process), std::invalid_argument for a name too long for an abstract socket
  /// (about 95 bytes) and std::system_error when the socket cannot be made.
  explicit BusMasterLock(std::string medium);
  ~BusMasterLock();
  BusMasterLock(BusMasterLock&& other) noexcept;
  BusMasterLock& operator=(BusMasterLock&& other) noexcept;
  BusMasterLock(const BusMasterLock&) = delete;
  BusMasterLock& operator=(const BusMasterLock&) = delete;

  [[nodiscard]] const std::string& medium() const { return medium_; }

 private:
  std::string medium_;
  int fd_ = -1;
};

}  // namespace cosmik::can
