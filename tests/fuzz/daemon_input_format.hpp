#pragma once
// The input of fuzz_daemon_inputs, shared with its seed maker: byte 0 picks the LCM message type,
// the rest is the datagram. Every message arrives at one fixed receive time, so a seed's utime
// decides once and for all whether it is fresh.
#include <cstdint>

#include "daemon/inputs/input_validation.hpp"

namespace cosmik::fuzz {

enum class DaemonInput : std::uint8_t { kHumanCapsules, kScene, kGoal, kCommand, kHumanKeypoints };
inline constexpr int kDaemonInputKinds = 5;

/// A plausible clock pair: 2025-12-12 on the wall clock, 5000 s after boot on the monotonic one.
inline constexpr daemon::ReceiveTime kFuzzReceiveTime{5'000'000'000'000, 1'765'540'000'000'000};

}  // namespace cosmik::fuzz
