#include "drivers/motor/motor_model.hpp"

#include <cmath>

namespace cosmik::can {
namespace {

bool spanOk(double lo, double hi) {
  return std::abs(lo) <= kMaxRangeMagnitude && std::abs(hi) <= kMaxRangeMagnitude && hi > lo;
}

}  // namespace

bool isValid(const MotorRanges& r) {
  return spanOk(r.p_min_rad, r.p_max_rad) && spanOk(r.v_min_rad_s, r.v_max_rad_s) &&
         spanOk(r.t_min_nm, r.t_max_nm) && spanOk(r.kp_min, r.kp_max) && spanOk(r.kd_min, r.kd_max);
}

MotorRanges rangesFor(MotorModel model) {
  switch (model) {
    case MotorModel::kAk80_9: return symmetricRanges(12.5, 50.0, 18.0);
    case MotorModel::kAk70_10: return symmetricRanges(12.5, 50.0, 25.0);
    case MotorModel::kDm4310: return symmetricRanges(12.5, 30.0, 10.0);
    case MotorModel::kDm4340: return symmetricRanges(12.5, 10.0, 28.0);
    case MotorModel::kDm8009: return symmetricRanges(12.5, 45.0, 54.0);
  }
  return MotorRanges{};
}

MotorFamily familyOf(MotorModel model) {
  switch (model) {
    case MotorModel::kAk80_9:
    case MotorModel::kAk70_10: return MotorFamily::kCubeMars;
    case MotorModel::kDm4310:
    case MotorModel::kDm4340:
    case MotorModel::kDm8009: return MotorFamily::kDamiao;
  }
  return MotorFamily::kDamiao;
}

const char* toString(MotorModel model) {
  switch (model) {
    case MotorModel::kAk80_9: return "AK80-9";
    case MotorModel::kAk70_10: return "AK70-10";
    case MotorModel::kDm4310: return "DM4310";
    case MotorModel::kDm4340: return "DM4340";
    case MotorModel::kDm8009: return "DM8009";
  }
  return "unknown";
}

}  // namespace cosmik::can
