#pragma once
// Wire format of the UDP loopback bus (loopback_bus.hpp): a datagram carries 1 to
// kLoopbackMaxFramesPerDatagram CAN frames sent together by one node, each as a record
//   "C" "K" version(1) flags(bit0 extended, bit1 FD, bit2 BRS) sender_index len
//   id(4 bytes, little-endian) data[len],
// records back to back, all naming the same sender. A one-frame datagram is one record.
// Pure functions on byte arrays, so the parser can be tested and fuzzed without sockets.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "drivers/can/can_frame.hpp"

namespace cosmik::can {

inline constexpr std::size_t kLoopbackHeaderBytes = 10;
inline constexpr std::size_t kLoopbackMaxRecordBytes = kLoopbackHeaderBytes + kMaxFdLen;
inline constexpr std::size_t kLoopbackMaxFramesPerDatagram = 16;
inline constexpr std::size_t kLoopbackMaxDatagramBytes = kLoopbackMaxFramesPerDatagram * kLoopbackMaxRecordBytes;

using LoopbackDatagram = std::array<std::uint8_t, kLoopbackMaxDatagramBytes>;

/// Writes `frames` (1 to kLoopbackMaxFramesPerDatagram of them, each passing isValid(): the bus
/// checks before it encodes) as sent by node `sender_index` into `out` and returns the
/// datagram's size.
[[nodiscard]] std::size_t encodeLoopbackDatagram(std::span<const CanFrame> frames, std::uint8_t sender_index,
                                                 LoopbackDatagram& out);

/// Parses one datagram into `frames` (room for kLoopbackMaxFramesPerDatagram) and returns how
/// many it holds; 0 for a datagram with a record of a wrong magic or version, a length byte
/// that overruns it or leaves a partial record, a frame that fails isValid(), records naming
/// different senders, or more records than fit. Flag bits above bit 2 are ignored. On success
/// `frames` hold the frames (rx_timestamp zero) and `sender_index` the sender byte; on failure
/// neither is touched.
[[nodiscard]] std::size_t parseLoopbackDatagram(std::span<const std::uint8_t> datagram,
                                                std::span<CanFrame, kLoopbackMaxFramesPerDatagram> frames,
                                                std::uint8_t& sender_index);

}  // namespace cosmik::can
