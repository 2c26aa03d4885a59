// Loopback-bus datagram parser (drivers/can/loopback_datagram.hpp). An accepted datagram holds
// valid frames of one sender and re-encodes to the same bytes, up to the flag bits the format
// does not assign.
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "drivers/can/loopback_datagram.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace cosmik::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::array<CanFrame, kLoopbackMaxFramesPerDatagram> frames;
  frames[0].id = 0x7FF;  // must survive a rejected parse
  std::uint8_t sender = 0xEE;
  const std::size_t n = parseLoopbackDatagram({data, size}, frames, sender);
  if (n == 0) {
    FUZZ_CHECK(frames[0].id == 0x7FF && sender == 0xEE);
    return 0;
  }
  FUZZ_CHECK(n <= kLoopbackMaxFramesPerDatagram && sender == data[4]);
  std::size_t at = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const CanFrame& frame = frames[k];
    FUZZ_CHECK(isValid(frame) && !frame.esi && frame.rx_timestamp.count() == 0);
    for (std::size_t i = frame.len; i < frame.data.size(); ++i) FUZZ_CHECK(frame.data[i] == 0);
    FUZZ_CHECK(data[at + 4] == sender && data[at + 5] == frame.len);
    at += kLoopbackHeaderBytes + frame.len;
  }
  FUZZ_CHECK(at == size);

  LoopbackDatagram again{};
  FUZZ_CHECK(encodeLoopbackDatagram({frames.data(), n}, sender, again) == size);
  at = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t record = kLoopbackHeaderBytes + frames[k].len;
    FUZZ_CHECK(again[at + 3] == (data[at + 3] & 0x07));
    FUZZ_CHECK(std::memcmp(again.data() + at, data + at, 3) == 0);
    FUZZ_CHECK(std::memcmp(again.data() + at + 4, data + at + 4, record - 4) == 0);
    at += record;
  }
  return 0;
}
