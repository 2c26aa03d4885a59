#pragma once
// One torque-loop cycle as the black box writes it: a TelemetrySample as a black_box_cycle_t.
#include "daemon/torque_loop/telemetry_sample.hpp"

namespace cosmik {
struct black_box_cycle_t;
}

namespace cosmik::daemon {

/// Channel of the events in a black-box log file.
inline constexpr const char* kBlackBoxChannel = "COSMIK_BLACK_BOX";

/// Every field of `m` from `s`, in the units of lcmtypes/black_box_cycle_t.lcm; the arrays get
/// s.dof entries.
void toBlackBoxCycle(const TelemetrySample& s, black_box_cycle_t& m);

}  // namespace cosmik::daemon
