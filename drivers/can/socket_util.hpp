#pragma once
// Small socket helpers shared by SocketCanBus and LoopbackBus: kernel receive timestamps,
// the kernel's drop counter, and waiting for input until a steady-clock deadline.

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <cstdint>

namespace cosmik::can::detail {

// Enables SO_TIMESTAMPNS and SO_RXQ_OVFL. Returns 0 or the errno of the failing setsockopt.
int enableRxMetadata(int fd);

struct RxMeta {
  std::chrono::nanoseconds timestamp{0};  // CLOCK_REALTIME; falls back to "now" if absent
  bool has_drop_count = false;
  std::uint32_t drop_count = 0;           // cumulative frames the kernel dropped on this socket
};

// recvmsg(MSG_DONTWAIT) into buf, with metadata. Returns the byte count, or -1 with errno.
// `msg_flags` receives msghdr.msg_flags (MSG_TRUNC etc.). `from` may be null.
ssize_t receiveWithMeta(int fd, void* buf, std::size_t len, sockaddr* from, socklen_t* from_len,
                        RxMeta& meta, int& msg_flags);

// Waits (ppoll) until fd is readable or the deadline passes. False on timeout.
bool waitReadable(int fd, std::chrono::steady_clock::time_point deadline);

std::chrono::nanoseconds realtimeNow();

// 127.0.0.1:port.
sockaddr_in loopbackAddress(std::uint16_t port);

}  // namespace cosmik::can::detail
