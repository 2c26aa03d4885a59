#pragma once
// What a test judging 1 kHz timing on a shared machine excuses as the host's doing, and how it
// tries again. Such a host holds processes off the CPU for milliseconds and the hypervisor takes
// the whole VM away now and then (steal time); a robot PC does neither. So an attempt the host
// spoilt is reported with its evidence and repeated a few times, and COSMIK_STRICT_TIMING=1 (a
// robot PC: PREEMPT_RT, isolated cores) excuses nothing.
#include <functional>

namespace cosmik::test {

/// COSMIK_STRICT_TIMING=1: no host stall is excused.
[[nodiscard]] bool strictTiming();

/// Steal of this share of the CPU time (all CPUs) or more over an attempt starves it: the 1 kHz
/// processes then measure the host, not the code (a quiet host steals well under 1 %; busy
/// phases of 20-60 % were seen).
constexpr double kStarvedShare = 0.05;

struct Attempts {
  int last = 0;               ///< the number of the attempt that ended the loop
  bool host_stalled = false;  ///< a host stall spoilt that one too
};

/// The retry loop: runs `attempt` with 1, 2, ... until it returns false (a host stall did not
/// spoil it) or `attempts` have run. `attempt` says itself, with the evidence, why it is spoilt.
Attempts repeatWhileAHostStallSpoils(int attempts, const std::function<bool(int attempt)>& attempt);

}  // namespace cosmik::test
