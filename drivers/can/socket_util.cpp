#include "drivers/can/socket_util.hpp"

#include <arpa/inet.h>
#include <poll.h>
#include <time.h>

#include <cerrno>
#include <cstring>

namespace cosmik::can::detail {

int enableRxMetadata(int fd) {
  const int on = 1;
  if (setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) != 0) return errno;
  if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) != 0) return errno;
  return 0;
}

std::chrono::nanoseconds realtimeNow() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

ssize_t receiveWithMeta(int fd, void* buf, std::size_t len, sockaddr* from, socklen_t* from_len,
                        RxMeta& meta, int& msg_flags) {
  // Room for one timespec and one u32 control message; lives on the stack, no allocation.
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  iovec iov{buf, len};
  msghdr msg{};
  msg.msg_name = from;
  msg.msg_namelen = from_len ? *from_len : 0;
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);

  const ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
  if (n < 0) return n;
  if (from_len) *from_len = msg.msg_namelen;
  msg_flags = msg.msg_flags;
  meta = RxMeta{};
  bool have_ts = false;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      meta.timestamp = std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
      have_ts = true;
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::memcpy(&meta.drop_count, CMSG_DATA(c), sizeof(meta.drop_count));
      meta.has_drop_count = true;
    }
  }
  if (!have_ts) meta.timestamp = realtimeNow();
  return n;
}

bool waitReadable(int fd, std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    const auto remaining = deadline - std::chrono::steady_clock::now();
    if (remaining <= std::chrono::steady_clock::duration::zero()) return false;
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(remaining).count();
    timespec ts{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
    pollfd p{fd, POLLIN, 0};
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r > 0) return true;
    if (r == 0) continue;  // re-check the clock: ppoll may wake a little early
    if (errno != EINTR) return false;
  }
}

sockaddr_in loopbackAddress(std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(port);
  return a;
}

}  // namespace cosmik::can::detail
