#pragma once
// Wire format of the UDP loopback bus (loopback_bus.hpp): one CAN frame per datagram,
//   "C" "K" version(1) flags(bit0 extended, bit1 FD, bit2 BRS) sender_index len
//   id(4 bytes, little-endian) data[len].
// Pure functions on byte arrays, so the parser can be tested and fuzzed without sockets.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/can_frame.hpp"

namespace cosmik::can {

inline constexpr std::size_t kLoopbackHeaderBytes = 10;
inline constexpr std::size_t kLoopbackMaxDatagramBytes = kLoopbackHeaderBytes + kMaxFdLen;

using LoopbackDatagram = std::array<std::uint8_t, kLoopbackMaxDatagramBytes>;

/// Writes `frame` as sent by node `sender_index` into `out` and returns the datagram's size.
/// `frame` must pass isValid() (the bus checks before it encodes).
[[nodiscard]] std::size_t encodeLoopbackDatagram(const CanFrame& frame, std::uint8_t sender_index,
                                                 LoopbackDatagram& out);

/// Parses one datagram. False for a wrong magic or version, a size that disagrees with the length
/// byte, and a frame that fails isValid(); flag bits above bit 2 are ignored. On success `frame`
/// holds the frame (rx_timestamp zero) and `sender_index` the sender byte.
[[nodiscard]] bool parseLoopbackDatagram(std::span<const std::uint8_t> datagram, CanFrame& frame,
                                         std::uint8_t& sender_index);

}  // namespace cosmik::can
