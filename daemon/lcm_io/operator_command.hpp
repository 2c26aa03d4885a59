#pragma once
// A validated command_t on its way from the LCM thread to the supervisor (main thread), which
// carries it out: enabling and disabling motors block, so they never run on the LCM thread.
#include <array>
#include <cstdint>

#include "rt/spsc_ring.hpp"

namespace cosmik::daemon {

enum class OperatorCommand : std::int8_t {  // command_t.COMMAND_* values
  kEnable = 1,
  kDisable = 2,
  kHold = 3,
  kStop = 4,
  kResume = 5,
};

[[nodiscard]] const char* toString(OperatorCommand command) noexcept;

struct OperatorRequest {
  OperatorCommand command = OperatorCommand::kHold;
  std::int64_t counter = 0;        ///< command_t.auth.counter
  std::array<char, 65> client{};  ///< NUL-terminated command_t.auth.client (at most 64 characters)
};

using OperatorQueue = rt::SpscRing<OperatorRequest, 64>;

}  // namespace cosmik::daemon
