#include "drivers/arm/master_filter.hpp"

namespace cosmik::arm {

can::ReceiveFilter masterFilter(const ArmDriverConfig& config, int bus) {
  can::ReceiveFilter f;
  f.error_classes = can::kMasterErrorClasses;
  // The driver's convention for the id format: above the 11-bit range means a 29-bit id.
  const auto exactly = [](std::uint32_t id) { return can::CanIdFilter{id, can::kMaxExtendedId, id > can::kMaxStandardId}; };
  for (const MotorConfig& m : config.motors) {
    if (m.bus != bus) continue;
    f.ids.push_back(exactly(m.reply_id));
    f.ids.push_back(exactly(m.command_id));
  }
  return f;
}

}  // namespace cosmik::arm
