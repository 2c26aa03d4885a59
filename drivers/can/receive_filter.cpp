#include "drivers/can/receive_filter.hpp"

#include <algorithm>

namespace cosmik::can {

bool CanIdFilter::matches(const CanFrame& frame) const {
  if (frame.extended != extended) return false;
  const std::uint32_t significant = mask & (extended ? kMaxExtendedId : kMaxStandardId);
  return ((frame.id ^ id) & significant) == 0;
}

bool ReceiveFilter::passes(const CanFrame& data_frame) const {
  return ids.empty() ||
         std::any_of(ids.begin(), ids.end(), [&](const CanIdFilter& f) { return f.matches(data_frame); });
}

}  // namespace cosmik::can
