#include "drivers/can/loopback_datagram.hpp"

#include <algorithm>
#include <cstring>

namespace cosmik::can {
namespace {

constexpr std::uint8_t kMagic0 = 'C';
constexpr std::uint8_t kMagic1 = 'K';
constexpr std::uint8_t kVersion = 1;
constexpr std::uint8_t kFlagExtended = 0x01, kFlagFd = 0x02, kFlagBrs = 0x04;

}  // namespace

std::size_t encodeLoopbackDatagram(std::span<const CanFrame> frames, std::uint8_t sender_index,
                                   LoopbackDatagram& out) {
  std::size_t at = 0;
  for (const CanFrame& frame : frames.first(std::min(frames.size(), kLoopbackMaxFramesPerDatagram))) {
    std::uint8_t* r = out.data() + at;
    r[0] = kMagic0;
    r[1] = kMagic1;
    r[2] = kVersion;
    r[3] = static_cast<std::uint8_t>((frame.extended ? kFlagExtended : 0) | (frame.fd ? kFlagFd : 0) |
                                     (frame.brs ? kFlagBrs : 0));
    r[4] = sender_index;
    r[5] = frame.len;
    for (int i = 0; i < 4; ++i) r[6 + i] = static_cast<std::uint8_t>(frame.id >> (8 * i));
    std::memcpy(r + kLoopbackHeaderBytes, frame.data.data(), frame.len);
    at += kLoopbackHeaderBytes + frame.len;
  }
  return at;
}

std::size_t parseLoopbackDatagram(std::span<const std::uint8_t> d,
                                  std::span<CanFrame, kLoopbackMaxFramesPerDatagram> frames,
                                  std::uint8_t& sender_index) {
  std::array<CanFrame, kLoopbackMaxFramesPerDatagram> parsed;
  std::size_t n = 0;
  std::size_t at = 0;
  while (at < d.size()) {
    const std::span<const std::uint8_t> r = d.subspan(at);
    if (n == parsed.size() || r.size() < kLoopbackHeaderBytes || r[0] != kMagic0 || r[1] != kMagic1 ||
        r[2] != kVersion || r.size() < kLoopbackHeaderBytes + r[5] || r[4] != d[4]) {
      return 0;
    }
    CanFrame& f = parsed[n];
    f.extended = (r[3] & kFlagExtended) != 0;
    f.fd = (r[3] & kFlagFd) != 0;
    f.brs = (r[3] & kFlagBrs) != 0;
    f.len = r[5];
    for (int i = 0; i < 4; ++i) f.id |= static_cast<std::uint32_t>(r[6 + i]) << (8 * i);
    if (!isValid(f)) return 0;
    std::memcpy(f.data.data(), r.data() + kLoopbackHeaderBytes, f.len);
    at += kLoopbackHeaderBytes + f.len;
    ++n;
  }
  if (n == 0) return 0;
  std::copy(parsed.begin(), parsed.begin() + static_cast<std::ptrdiff_t>(n), frames.begin());
  sender_index = d[4];
  return n;
}

}  // namespace cosmik::can
