// Loopback-bus datagram parser (drivers/can/loopback_datagram.hpp). An accepted datagram holds a
// valid frame and re-encodes to the same bytes, up to the flag bits the format does not assign.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "drivers/can/loopback_datagram.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using namespace cosmik::can;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  CanFrame frame;
  frame.id = 0x7FF;  // must survive a rejected parse
  std::uint8_t sender = 0xEE;
  if (!parseLoopbackDatagram({data, size}, frame, sender)) {
    FUZZ_CHECK(frame.id == 0x7FF && sender == 0xEE);
    return 0;
  }
  FUZZ_CHECK(isValid(frame) && !frame.esi && frame.rx_timestamp.count() == 0);
  FUZZ_CHECK(size == kLoopbackHeaderBytes + frame.len && sender == data[4]);
  for (std::size_t i = frame.len; i < frame.data.size(); ++i) FUZZ_CHECK(frame.data[i] == 0);

  LoopbackDatagram again{};
  FUZZ_CHECK(encodeLoopbackDatagram(frame, sender, again) == size);
  FUZZ_CHECK(again[3] == (data[3] & 0x07));
  FUZZ_CHECK(std::memcmp(again.data(), data, 3) == 0);
  FUZZ_CHECK(std::memcmp(again.data() + 4, data + 4, size - 4) == 0);
  return 0;
}
