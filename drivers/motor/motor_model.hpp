#pragma once
// Motor families and models that speak the MIT ("mini cheetah") CAN protocol, and the value
// ranges each one maps onto the protocol's fixed-point fields.

#include <cstdint>

namespace cosmik::can {

// Reply layout differs by family; the command layout is shared.
enum class MotorFamily : std::uint8_t {
  kCubeMars,  // AK series: reply = id, p16, v12, t12 [, temperature, error code]
  kDamiao,    // DM series: reply = (status << 4 | id), p16, v12, t12, T_mos, T_rotor
};

enum class MotorModel : std::uint8_t { kAk80_9, kAk70_10, kDm4310, kDm4340, kDm8009 };

// Linear map limits of each field. The motor firmware holds the same values (Damiao: the
// PMAX/VMAX/TMAX registers), so these must match the motor's configuration.
struct MotorRanges {
  double p_min_rad = -12.5, p_max_rad = 12.5;      // position, 16 bit
  double v_min_rad_s = -30.0, v_max_rad_s = 30.0;  // velocity, 12 bit
  double t_min_nm = -10.0, t_max_nm = 10.0;        // torque (feed-forward and reply), 12 bit
  double kp_min = 0.0, kp_max = 500.0;             // stiffness [N·m/rad], 12 bit
  double kd_min = 0.0, kd_max = 5.0;               // damping [N·m·s/rad], 12 bit
};

// Symmetric ranges [-p, p], [-v, v], [-t, t] with the usual gain ranges kp 0..500, kd 0..5.
[[nodiscard]] constexpr MotorRanges symmetricRanges(double p_max_rad, double v_max_rad_s,
                                                    double t_max_nm) {
  MotorRanges r;
  r.p_min_rad = -p_max_rad;
  r.p_max_rad = p_max_rad;
  r.v_min_rad_s = -v_max_rad_s;
  r.v_max_rad_s = v_max_rad_s;
  r.t_min_nm = -t_max_nm;
  r.t_max_nm = t_max_nm;
  return r;
}

// Largest |limit| a range may have. Real motors stay far below; the bound keeps the codec's
// fixed-point arithmetic ((max - min) times 2^16 - 1) finite, so no value decodes to inf or NaN.
inline constexpr double kMaxRangeMagnitude = 1e6;

// Every span positive, every limit within +-kMaxRangeMagnitude. Custom ranges must pass this
// before they reach the codec.
[[nodiscard]] bool isValid(const MotorRanges& r);

// Factory ranges of a model. Sources:
//  - AK80-9 (P 12.5, V 50, T 18) and AK70-10 (P 12.5, V 50, T 25): CubeMars "AK Series
//    Actuator Driver Manual" (v1.0.8), §5.3 MIT mode, per-module range table; kp 0..500,
//    kd 0..5 from the same section.
//  - DM4310 (12.5, 30, 10), DM4340 (12.5, 10, 28), DM8009 (12.5, 45, 54): Damiao factory
//    PMAX/VMAX/TMAX as used by OpenArm's CAN library (enactic/openarm_can,
//    dm_motor_constants.hpp); kp 0..500, kd 0..5 from its MIT packing.
[[nodiscard]] MotorRanges rangesFor(MotorModel model);
[[nodiscard]] MotorFamily familyOf(MotorModel model);
[[nodiscard]] const char* toString(MotorModel model);

}  // namespace cosmik::can
