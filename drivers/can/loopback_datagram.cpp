#include "drivers/can/loopback_datagram.hpp"

#include <cstring>

namespace cosmik::can {
namespace {

constexpr std::uint8_t kMagic0 = 'C';
constexpr std::uint8_t kMagic1 = 'K';
constexpr std::uint8_t kVersion = 1;
constexpr std::uint8_t kFlagExtended = 0x01, kFlagFd = 0x02, kFlagBrs = 0x04;

}  // namespace

std::size_t encodeLoopbackDatagram(const CanFrame& frame, std::uint8_t sender_index,
                                   LoopbackDatagram& out) {
  out[0] = kMagic0;
  out[1] = kMagic1;
  out[2] = kVersion;
  out[3] = static_cast<std::uint8_t>((frame.extended ? kFlagExtended : 0) | (frame.fd ? kFlagFd : 0) |
                                     (frame.brs ? kFlagBrs : 0));
  out[4] = sender_index;
  out[5] = frame.len;
  for (int i = 0; i < 4; ++i) out[6 + i] = static_cast<std::uint8_t>(frame.id >> (8 * i));
  std::memcpy(out.data() + kLoopbackHeaderBytes, frame.data.data(), frame.len);
  return kLoopbackHeaderBytes + frame.len;
}

bool parseLoopbackDatagram(std::span<const std::uint8_t> d, CanFrame& frame, std::uint8_t& sender_index) {
  if (d.size() < kLoopbackHeaderBytes || d[0] != kMagic0 || d[1] != kMagic1 || d[2] != kVersion ||
      d.size() != kLoopbackHeaderBytes + d[5]) {
    return false;
  }
  CanFrame f;
  f.extended = (d[3] & kFlagExtended) != 0;
  f.fd = (d[3] & kFlagFd) != 0;
  f.brs = (d[3] & kFlagBrs) != 0;
  f.len = d[5];
  for (int i = 0; i < 4; ++i) f.id |= static_cast<std::uint32_t>(d[6 + i]) << (8 * i);
  if (!isValid(f)) return false;
  std::memcpy(f.data.data(), d.data() + kLoopbackHeaderBytes, f.len);
  frame = f;
  sender_index = d[4];
  return true;
}

}  // namespace cosmik::can
