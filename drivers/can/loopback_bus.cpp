#include "drivers/can/loopback_bus.hpp"

#include <arpa/inet.h>
#include <linux/filter.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <system_error>
#include <vector>

#include "drivers/can/loopback_datagram.hpp"
#include "drivers/can/skipped_frames.hpp"
#include "drivers/can/socket_util.hpp"

namespace cosmik::can {
namespace {

[[noreturn]] void fail(int err, const std::string& who, const std::string& what) {
  throw std::system_error(err, std::generic_category(), "loopback bus " + who + ": " + what);
}

std::uint32_t byteSwapped(std::uint32_t v) { return __builtin_bswap32(v); }

/// The kernel's half of `filter` on a loopback socket: a well-formed one-frame datagram passes
/// when an entry matches its id and format. Anything else the kernel cannot judge (short, another magic)
/// goes up, so receive() counts it as invalid. A UDP socket's filter sees the UDP header first.
std::vector<sock_filter> kernelProgram(const ReceiveFilter& filter) {
  constexpr std::uint32_t kUdp = 8, kKeep = 0xffffffff, kDrop = 0;
  constexpr std::uint32_t kFlags = kUdp + 3, kLen = kUdp + 5, kId = kUdp + 6;  // loopback_datagram.hpp's layout
  std::vector<sock_filter> p;
  p.push_back(BPF_STMT(BPF_LD | BPF_W | BPF_LEN, 0));
  p.push_back(BPF_JUMP(BPF_JMP | BPF_JGE | BPF_K, kUdp + kLoopbackHeaderBytes, 1, 0));
  p.push_back(BPF_STMT(BPF_RET | BPF_K, kKeep));
  p.push_back(BPF_STMT(BPF_LD | BPF_H | BPF_ABS, kUdp));
  p.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, ('C' << 8) | 'K', 1, 0));
  p.push_back(BPF_STMT(BPF_RET | BPF_K, kKeep));
  // A datagram of several frames (longer than its first record) goes up whole: receive()
  // filters each of its frames.
  p.push_back(BPF_STMT(BPF_LD | BPF_B | BPF_ABS, kLen));
  p.push_back(BPF_STMT(BPF_ALU | BPF_ADD | BPF_K, kUdp + kLoopbackHeaderBytes));
  p.push_back(BPF_STMT(BPF_MISC | BPF_TAX, 0));
  p.push_back(BPF_STMT(BPF_LD | BPF_W | BPF_LEN, 0));
  p.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_X, 0, 1, 0));
  p.push_back(BPF_STMT(BPF_RET | BPF_K, kKeep));
  for (const CanIdFilter& f : filter.ids) {
    const std::uint32_t significant = f.mask & (f.extended ? kMaxExtendedId : kMaxStandardId);
    // Each entry's jumps stay inside it: any number of entries fits the 8-bit offsets.
    p.push_back(BPF_STMT(BPF_LD | BPF_B | BPF_ABS, kFlags));
    p.push_back(BPF_STMT(BPF_ALU | BPF_AND | BPF_K, 1));  // bit 0: extended
    p.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, f.extended ? 1u : 0u, 0, 4));
    p.push_back(BPF_STMT(BPF_LD | BPF_W | BPF_ABS, kId));  // little-endian on the wire: loads byte-swapped
    p.push_back(BPF_STMT(BPF_ALU | BPF_AND | BPF_K, byteSwapped(significant)));
    p.push_back(BPF_JUMP(BPF_JMP | BPF_JEQ | BPF_K, byteSwapped(f.id & significant), 0, 1));
    p.push_back(BPF_STMT(BPF_RET | BPF_K, kKeep));
  }
  p.push_back(BPF_STMT(BPF_RET | BPF_K, kDrop));
  return p;
}

}  // namespace

std::uint16_t loopbackBasePort(std::string_view bus_name) {
  std::uint32_t h = 2166136261u;
  for (const char c : bus_name) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 16777619u;
  }
  return static_cast<std::uint16_t>(20000u + 16u * (h % 512u));
}

LoopbackBus::LoopbackBus(LoopbackOptions options) : options_(std::move(options)) {
  base_port_ = options_.base_port != 0 ? options_.base_port : loopbackBasePort(options_.bus_name);
  name_ = "loopback:" + options_.bus_name + "/" + std::to_string(options_.node_index);
  if (options_.node_count < 2 || options_.node_count > kLoopbackMaxNodes ||
      options_.node_index < 0 || options_.node_index >= options_.node_count) {
    fail(EINVAL, name_, "node_index must be in [0, node_count) and node_count in [2, 16]");
  }
  if (static_cast<int>(base_port_) + options_.node_count > 65535) {
    fail(EINVAL, name_, "base_port + node_count exceeds 65535");
  }

  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) fail(errno, name_, "socket(AF_INET, SOCK_DGRAM) failed");
  try {
    if (options_.receive_buffer_bytes > 0 &&
        ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &options_.receive_buffer_bytes, sizeof(int)) != 0) {
      fail(errno, name_, "setsockopt(SO_RCVBUF) failed");
    }
    if (const int err = detail::enableRxMetadata(fd_); err != 0) {
      fail(err, name_, "setsockopt(SO_TIMESTAMPNS/SO_RXQ_OVFL) failed");
    }
    if (!options_.filter.ids.empty()) {  // before bind: nothing unfiltered can queue
      const std::vector<sock_filter> program = kernelProgram(options_.filter);
      const sock_fprog prog{static_cast<unsigned short>(program.size()), const_cast<sock_filter*>(program.data())};
      if (::setsockopt(fd_, SOL_SOCKET, SO_ATTACH_FILTER, &prog, sizeof(prog)) != 0)
        fail(errno, name_, "setsockopt(SO_ATTACH_FILTER) failed");
    }
    const sockaddr_in self = detail::loopbackAddress(port());
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&self), sizeof(self)) != 0) {
      fail(errno, name_, "bind(127.0.0.1:" + std::to_string(port()) + ") failed");
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

LoopbackBus::~LoopbackBus() {
  if (fd_ >= 0) ::close(fd_);
}

bool LoopbackBus::send(const CanFrame& frame) {
  bool accepted = false;
  return sendBurst({&frame, 1}, {&accepted, 1}) == 1;
}

int LoopbackBus::sendBurst(std::span<const CanFrame> frames, std::span<bool> accepted) {
  int total = 0;
  for (std::size_t first = 0; first < frames.size(); first += kLoopbackMaxFramesPerDatagram) {
    const std::size_t end = std::min(frames.size(), first + kLoopbackMaxFramesPerDatagram);
    std::array<CanFrame, kLoopbackMaxFramesPerDatagram> valid;
    std::size_t n_valid = 0;
    for (std::size_t i = first; i < end; ++i) {
      accepted[i] = isValid(frames[i]);
      if (accepted[i]) valid[n_valid++] = frames[i];
      else counters_.addTxInvalid();
    }
    if (n_valid == 0) continue;
    // The burst's valid frames travel as one datagram to each peer: they are accepted together
    // or refused together.
    LoopbackDatagram buf;
    const std::size_t size =
        encodeLoopbackDatagram({valid.data(), n_valid}, static_cast<std::uint8_t>(options_.node_index), buf);
    bool full = false;
    int other_err = 0;
    for (int j = 0; j < options_.node_count; ++j) {
      if (j == options_.node_index && !options_.receive_own) continue;
      const sockaddr_in to = detail::loopbackAddress(static_cast<std::uint16_t>(base_port_ + j));
      ssize_t n;
      do {
        n = ::sendto(fd_, buf.data(), size, MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
      } while (n < 0 && errno == EINTR);
      if (n >= 0) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
        full = true;
      } else if (errno != ECONNREFUSED) {  // a peer that is not up is not an error on a bus
        other_err = errno;
      }
    }
    const bool sent = !full && other_err == 0;
    for (std::size_t i = first; i < end; ++i) {
      if (!accepted[i]) continue;
      accepted[i] = sent;
      if (sent) counters_.addTx();
      else if (full) counters_.addTxDropped();
      else counters_.addTxError(other_err);
    }
    total += sent ? static_cast<int>(n_valid) : 0;
  }
  return total;
}

int LoopbackBus::receive(CanFrame* out, int max, std::chrono::steady_clock::time_point deadline) {
  int count = 0;
  detail::SkippedFrames skipped(max, deadline);
  bool stop_reading = false;
  while (count < max) {
    if (unread_count_ > 0) {  // frames of a datagram an earlier call read part of
      out[count++] = unread_[unread_head_++];
      --unread_count_;
      continue;
    }
    if (stop_reading) break;
    std::uint8_t buf[kLoopbackMaxDatagramBytes + 1];  // one spare byte to detect oversize datagrams
    sockaddr_in from{};
    socklen_t from_len = sizeof(from);
    detail::RxMeta meta;
    int flags = 0;
    const ssize_t n = detail::receiveWithMeta(fd_, buf, sizeof(buf),
                                              reinterpret_cast<sockaddr*>(&from), &from_len, meta, flags);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK) {
        if (!detail::waitReadable(fd_, deadline)) break;
        continue;
      }
      if (errno == ECONNREFUSED) continue;  // stale ICMP report from a peer that was down
      counters_.addRxError(errno);
      break;
    }
    if (meta.has_drop_count) counters_.setRxDroppedTotal(meta.drop_count);

    // Accept only well-formed datagrams from 127.0.0.1 ports of this bus that name their port's
    // node as sender. (This node's own datagrams always parse: send() encodes valid frames only.)
    const int src_port = ntohs(from.sin_port);
    const int sender = src_port - base_port_;
    const bool from_bus = from_len == sizeof(from) && from.sin_family == AF_INET &&
                          from.sin_addr.s_addr == htonl(INADDR_LOOPBACK) && sender >= 0 &&
                          sender < options_.node_count;
    std::array<CanFrame, kLoopbackMaxFramesPerDatagram> frames;
    std::uint8_t sender_index = 0;
    const std::size_t parsed =
        !from_bus || (flags & MSG_TRUNC) != 0
            ? 0
            : parseLoopbackDatagram({buf, static_cast<std::size_t>(n)}, frames, sender_index);
    if (parsed == 0 || sender_index != sender) {
      counters_.addRxInvalid();
      stop_reading = skipped.endCall();
      continue;
    }
    unread_head_ = 0;
    for (std::size_t i = 0; i < parsed; ++i) {
      if ((sender == options_.node_index && !options_.receive_own) || !options_.filter.passes(frames[i])) {
        stop_reading = skipped.endCall() || stop_reading;
        continue;
      }
      frames[i].rx_timestamp = meta.timestamp;
      unread_[static_cast<std::size_t>(unread_count_++)] = frames[i];
    }
  }
  counters_.addRx(static_cast<std::uint64_t>(count));
  return count;
}

int LoopbackBus::takeErrorEvents(CanErrorEvent* out, int max) {
  return counters_.takeErrorEvents(out, max);
}

}  // namespace cosmik::can
