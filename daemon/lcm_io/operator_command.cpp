#include "daemon/lcm_io/operator_command.hpp"

namespace cosmik::daemon {

const char* toString(OperatorCommand command) noexcept {
  switch (command) {
    case OperatorCommand::kEnable: return "ENABLE";
    case OperatorCommand::kDisable: return "DISABLE";
    case OperatorCommand::kHold: return "HOLD";
    case OperatorCommand::kStop: return "STOP";
    case OperatorCommand::kResume: return "RESUME";
  }
  return "?";
}

}  // namespace cosmik::daemon
