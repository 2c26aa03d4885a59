#include "drivers/can/socketcan_bus.hpp"

#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>
#include <vector>

#include "drivers/can/skipped_frames.hpp"
#include "drivers/can/socket_util.hpp"

namespace cosmik::can {
namespace {

[[noreturn]] void fail(int err, const std::string& iface, const std::string& what) {
  std::string msg = "socketcan: " + iface + ": " + what;
  if (err == EAFNOSUPPORT) msg += " (this kernel has no CAN support; use the loopback bus)";
  if (err == ENODEV) msg += " (no such CAN interface; is the link created and up?)";
  throw std::system_error(err, std::generic_category(), msg);
}

}  // namespace

SocketCanBus::SocketCanBus(SocketCanOptions options) : options_(std::move(options)) {
  const std::string& ifn = options_.interface;
  if (ifn.empty() || ifn.size() >= IFNAMSIZ) fail(EINVAL, ifn, "interface name empty or too long");

  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) fail(errno, ifn, "socket(PF_CAN) failed");

  try {
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, ifn.c_str(), IFNAMSIZ - 1);
    if (::ioctl(fd_, SIOCGIFINDEX, &ifr) != 0) fail(errno, ifn, "ioctl(SIOCGIFINDEX) failed");
    const int ifindex = ifr.ifr_ifindex;

    if (options_.fd) {
      if (::ioctl(fd_, SIOCGIFMTU, &ifr) != 0) fail(errno, ifn, "ioctl(SIOCGIFMTU) failed");
      if (ifr.ifr_mtu != static_cast<int>(CANFD_MTU)) {
        fail(EPROTONOSUPPORT, ifn,
             "CAN FD requested but the interface MTU is " + std::to_string(ifr.ifr_mtu) +
                 " (set it with: ip link set " + ifn + " mtu 72 or type can fd on)");
      }
      const int on = 1;
      if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) != 0) {
        fail(errno, ifn, "setsockopt(CAN_RAW_FD_FRAMES) failed");
      }
    }

    if (!options_.filter.ids.empty()) {
      std::vector<can_filter> kf;
      kf.reserve(options_.filter.ids.size());
      for (const CanIdFilter& f : options_.filter.ids) {
        const canid_t fmt = f.extended ? CAN_EFF_FLAG : 0;
        const canid_t idmask = f.extended ? CAN_EFF_MASK : CAN_SFF_MASK;
        // Format and RTR bits are part of the mask so only data frames of that format pass.
        kf.push_back(can_filter{(f.id & idmask) | fmt, (f.mask & idmask) | CAN_EFF_FLAG | CAN_RTR_FLAG});
      }
      if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(),
                       static_cast<socklen_t>(kf.size() * sizeof(can_filter))) != 0) {
        fail(errno, ifn, "setsockopt(CAN_RAW_FILTER) failed");
      }
    }

    const can_err_mask_t err_mask = options_.filter.error_classes & CAN_ERR_MASK;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) != 0) {
      fail(errno, ifn, "setsockopt(CAN_RAW_ERR_FILTER) failed");
    }
    if (options_.receive_own) {
      const int on = 1;
      if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof(on)) != 0) {
        fail(errno, ifn, "setsockopt(CAN_RAW_RECV_OWN_MSGS) failed");
      }
    }
    if (options_.send_buffer_bytes > 0 &&
        ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &options_.send_buffer_bytes, sizeof(int)) != 0) {
      fail(errno, ifn, "setsockopt(SO_SNDBUF) failed");
    }
    if (const int err = detail::enableRxMetadata(fd_); err != 0) {
      fail(err, ifn, "setsockopt(SO_TIMESTAMPNS/SO_RXQ_OVFL) failed");
    }

    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) != 0) {
      fail(errno, ifn, "bind failed");
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

SocketCanBus::~SocketCanBus() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanBus::send(const CanFrame& frame) {
  if ((frame.fd && !options_.fd) || !isValid(frame)) {
    counters_.addTxInvalid();
    return false;
  }
  ssize_t n;
  if (frame.fd) {
    canfd_frame kf;
    if (!toKernel(frame, kf)) {
      counters_.addTxInvalid();
      return false;
    }
    n = ::send(fd_, &kf, CANFD_MTU, MSG_DONTWAIT);
  } else {
    can_frame kf;
    if (!toKernel(frame, kf)) {
      counters_.addTxInvalid();
      return false;
    }
    n = ::send(fd_, &kf, CAN_MTU, MSG_DONTWAIT);
  }
  if (n >= 0) {
    counters_.addTx();
    return true;
  }
  // ENOBUFS: the interface queue is full (the usual sign of a bus nobody acknowledges).
  if (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK) {
    counters_.addTxDropped();
  } else {
    counters_.addTxError(errno);
  }
  return false;
}

int SocketCanBus::receive(CanFrame* out, int max, std::chrono::steady_clock::time_point deadline) {
  int count = 0;
  detail::SkippedFrames skipped(max, deadline);
  while (count < max) {
    canfd_frame kf;
    detail::RxMeta meta;
    int flags = 0;
    const ssize_t n = detail::receiveWithMeta(fd_, &kf, sizeof(kf), nullptr, nullptr, meta, flags);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        if (!detail::waitReadable(fd_, deadline)) break;
        continue;
      }
      counters_.addRxError(errno);
      break;
    }
    if (meta.has_drop_count) counters_.setRxDroppedTotal(meta.drop_count);
    if ((flags & MSG_TRUNC) != 0 || (n != static_cast<ssize_t>(CAN_MTU) &&
                                     n != static_cast<ssize_t>(CANFD_MTU))) {
      counters_.addRxInvalid();
      if (skipped.endCall()) break;
      continue;
    }
    if ((kf.can_id & CAN_ERR_FLAG) != 0) {
      can_frame ef;
      std::memcpy(&ef, &kf, sizeof(ef));
      CanErrorEvent ev = decodeErrorFrame(ef);
      ev.timestamp = meta.timestamp;
      counters_.onErrorEvent(ev);
      if (skipped.endCall()) break;
      continue;
    }
    CanFrame& f = out[count];
    if (!fromKernel(kf, n == static_cast<ssize_t>(CANFD_MTU), f)) {
      counters_.addRxInvalid();
      if (skipped.endCall()) break;
      continue;
    }
    f.rx_timestamp = meta.timestamp;
    ++count;
  }
  counters_.addRx(static_cast<std::uint64_t>(count));
  return count;
}

int SocketCanBus::takeErrorEvents(CanErrorEvent* out, int max) {
  return counters_.takeErrorEvents(out, max);
}

}  // namespace cosmik::can
