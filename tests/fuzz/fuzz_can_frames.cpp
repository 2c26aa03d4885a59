// The SocketCAN receive path without a socket: error-frame decoding (can_error.hpp) and the
// kernel-structure conversions (can_frame.hpp) on arbitrary structure contents.
// Input: byte 0 selects classic can_frame (bit0 = 0) or canfd_frame read as FD or classic MTU
// (bit1); the rest fills the structure (can_id, len, flags, reserved bytes, data).
#include <linux/can.h>
#include <linux/can/error.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "drivers/can/can_error.hpp"
#include "drivers/can/can_frame.hpp"
#include "tests/fuzz/fuzz_check.hpp"

namespace {

using namespace cosmik::can;

void checkErrorFrame(const ::can_frame& k) {
  const CanErrorEvent ev = decodeErrorFrame(k);
  FUZZ_CHECK(ev.classes == (k.can_id & CAN_ERR_MASK));
  const unsigned n = std::min<unsigned>(k.len, CAN_ERR_DLC);
  auto byte = [&](unsigned i) -> std::uint8_t { return i < n ? k.data[i] : 0; };
  // A field is set only when its class announces it, and then from its byte.
  FUZZ_CHECK(ev.lost_arbitration_bit == (ev.has(CAN_ERR_LOSTARB) ? byte(0) : 0));
  FUZZ_CHECK(ev.controller == (ev.has(CAN_ERR_CRTL) ? byte(1) : 0));
  FUZZ_CHECK(ev.protocol_type == (ev.has(CAN_ERR_PROT) ? byte(2) : 0));
  FUZZ_CHECK(ev.protocol_location == (ev.has(CAN_ERR_PROT) ? byte(3) : 0));
  FUZZ_CHECK(ev.transceiver == (ev.has(CAN_ERR_TRX) ? byte(4) : 0));
  FUZZ_CHECK(ev.has_counters == ev.has(CAN_ERR_CNT));
  FUZZ_CHECK(ev.tx_error_count == (ev.has_counters ? byte(6) : 0));
  FUZZ_CHECK(ev.rx_error_count == (ev.has_counters ? byte(7) : 0));
  if (ev.has(CAN_ERR_BUSOFF)) FUZZ_CHECK(ev.state_changed && ev.state == BusState::kBusOff);
  if (!ev.state_changed) FUZZ_CHECK(ev.state == BusState::kActive);
  FUZZ_CHECK(toString(ev.state) != nullptr);
}

void checkFrame(const CanFrame& f, canid_t can_id, std::size_t len, const std::uint8_t* bytes) {
  FUZZ_CHECK(f.extended == ((can_id & CAN_EFF_FLAG) != 0));
  FUZZ_CHECK(f.id == (can_id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)));
  FUZZ_CHECK(f.len == len && std::memcmp(f.data.data(), bytes, len) == 0);
  for (std::size_t i = len; i < f.data.size(); ++i) FUZZ_CHECK(f.data[i] == 0);
}

void checkClassic(const ::can_frame& k) {
  if (isErrorFrame(k)) checkErrorFrame(k);
  CanFrame f;
  const bool ok = fromKernel(k, f);
  FUZZ_CHECK(ok == (!isErrorFrame(k) && k.len <= CAN_MAX_DLEN));
  if (!ok) return;
  checkFrame(f, k.can_id, k.len, k.data);
  FUZZ_CHECK(isValid(f) && !f.fd);
  ::can_frame back{};
  FUZZ_CHECK(toKernel(f, back));
  FUZZ_CHECK(back.can_id == (k.can_id & (CAN_EFF_FLAG | (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK))));
  FUZZ_CHECK(back.len == k.len && std::memcmp(back.data, k.data, k.len) == 0);
}

void checkFd(const ::canfd_frame& k, bool is_fd) {
  CanFrame f;
  const bool ok = fromKernel(k, is_fd, f);
  FUZZ_CHECK(ok == ((k.can_id & CAN_ERR_FLAG) == 0 && k.len <= (is_fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN)));
  if (!ok) return;
  checkFrame(f, k.can_id, k.len, k.data);
  FUZZ_CHECK(f.fd == is_fd && f.brs == (is_fd && (k.flags & CANFD_BRS) != 0));
  FUZZ_CHECK(f.esi == (is_fd && (k.flags & CANFD_ESI) != 0));
  // The kernel only hands out DLC lengths; anything else must not pass as a valid frame.
  if (!isValid(f)) {
    FUZZ_CHECK(is_fd && !isValidFdLength(k.len));
    return;
  }
  ::canfd_frame back{};
  FUZZ_CHECK(toKernel(f, back));
  FUZZ_CHECK(back.len == k.len && std::memcmp(back.data, k.data, k.len) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return -1;
  const std::uint8_t mode = data[0];
  const std::uint8_t* body = data + 1;
  const std::size_t n = size - 1;
  if ((mode & 0x01) == 0) {
    ::can_frame k{};
    std::memcpy(&k, body, std::min(n, sizeof(k)));
    checkClassic(k);
  } else {
    ::canfd_frame k{};
    std::memcpy(&k, body, std::min(n, sizeof(k)));
    checkFd(k, (mode & 0x02) != 0);
  }
  return 0;
}
