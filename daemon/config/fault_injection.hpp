#pragma once
// Faults cosmikd injects into itself so that the fault-injection tests can reach the reactions
// to a broken planner through the real daemon (tests/integration/cosmikd_fault_matrix_test.cpp).
// The config loader accepts them only when every arm bus is a loopback bus, i.e. against the
// simulated arm: never against real motors.
#include <chrono>
#include <cstdint>

namespace cosmik::daemon {

enum class PlannerFault : std::uint8_t {
  kNone,
  kStall,    ///< the planner thread sleeps `stall` once, inside its planning step
  kCrash,    ///< the planner thread throws and ends
  kNanPlan,  ///< every plan from then on carries a NaN acceleration
  kBlind,    ///< from then on the planner ignores people: it plans, and guards, as if nobody were there
};

struct FaultInjection {
  PlannerFault planner = PlannerFault::kNone;
  std::int64_t at_plan = 50;              ///< planning step (1-based, counted since start) the fault begins at
  std::chrono::milliseconds stall{200};   ///< kStall only
};

[[nodiscard]] inline const char* toString(PlannerFault fault) noexcept {
  switch (fault) {
    case PlannerFault::kNone: return "none";
    case PlannerFault::kStall: return "stall";
    case PlannerFault::kCrash: return "crash";
    case PlannerFault::kNanPlan: return "nan_plan";
    case PlannerFault::kBlind: return "blind";
  }
  return "?";
}

}  // namespace cosmik::daemon
