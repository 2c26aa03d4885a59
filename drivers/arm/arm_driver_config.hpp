#pragma once
// Configuration of an arm driven over 1..M CAN buses: which motor sits on which bus under which
// identifiers, how motor-side values map to joint-side values, and the cycle timing.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "drivers/motor/motor_model.hpp"
#include "planner/config/yaml_map.hpp"

namespace cosmik::arm {

/// One CAN channel. Classic CAN when data_bitrate_bps == 0, CAN FD with bit-rate switch otherwise.
struct BusConfig {
  std::string name;                   ///< "can0"; shown in reports
  std::string uri;                    ///< transport for makeBus(); default "socketcan:<name>"
  double bitrate_bps = 1'000'000.0;   ///< nominal (arbitration) bit rate. [bit/s]
  double data_bitrate_bps = 0.0;      ///< FD data-phase bit rate, 0 = classic CAN. [bit/s]
  [[nodiscard]] bool fd() const { return data_bitrate_bps > 0.0; }
};

/// One joint's motor. Joint-side = direction * motor-side / gear_ratio + offset_rad (positions),
/// joint torque = direction * gear_ratio * motor torque. gear_ratio is a reduction outside the
/// motor (belt, planetary stage): the model's ranges are already the motor's output shaft.
struct MotorConfig {
  std::string joint;                  ///< joint name (informational, for reports)
  int bus = 0;                        ///< index into ArmDriverConfig::buses
  std::uint32_t command_id = 0;       ///< CAN id the motor listens on (Damiao: ESC_ID)
  std::uint32_t reply_id = 0;         ///< CAN id the motor answers on (Damiao: MST_ID)
  can::MotorFamily family = can::MotorFamily::kDamiao;
  can::MotorRanges ranges;            ///< motor-side MIT field ranges (must match the firmware)
  double direction = 1.0;             ///< +1 or -1
  double offset_rad = 0.0;            ///< joint position at motor position 0. [rad]
  double gear_ratio = 1.0;            ///< motor turns per joint turn, > 0
};

enum class BusLoadPolicy { kReject, kWarn };

struct ArmDriverConfig {
  std::vector<BusConfig> buses;
  std::vector<MotorConfig> motors;    ///< in joint order, at most kMaxJoints
  std::chrono::microseconds period{1000};          ///< torque loop period
  std::chrono::microseconds reply_deadline{800};   ///< replies expected within this after sending
  BusLoadPolicy bus_load_policy = BusLoadPolicy::kReject;
  double bus_load_limit = 1.0;        ///< worst-case busy time / period above which the policy acts
  /// Holding brakes keep the arm where it is when the motors are off. Without them a disabled
  /// arm falls, so DISABLE over LCM stops and holds instead.
  bool brakes = false;
};

/// Reads the `arm` map of a config file (format: drivers/arm/panda_sim_arm.yaml). Keys:
/// period_us, reply_deadline_us, bus_load (reject|warn), bus_load_limit, brakes, buses[] {name, uri,
/// bitrate, data_bitrate (0/absent: classic)}, motors[] {joint, bus (name), command_id,
/// reply_id, model (AK80-9, AK70-10, DM4310, DM4340, DM8009) and/or ranges {p_max_rad,
/// v_max_rad_s, t_max_nm, kp_max, kd_max} (symmetric, override the model's), family
/// (damiao|cubemars, for custom ranges), direction, offset_rad, gear_ratio}. How many missed
/// replies make a fault is the torque loop's decision (TorqueLoopConfig::missed_reply_limit),
/// not the driver's. Throws std::invalid_argument naming the key, e.g.
/// "cosmikd.yaml: arm.motors[3].reply_id: duplicated (also motors[1])".
[[nodiscard]] ArmDriverConfig loadArmDriverConfig(const config::YamlMap& arm);

/// Loads `path` and reads its top-level `arm` map; errors start with "<path>: arm".
[[nodiscard]] ArmDriverConfig loadArmDriverConfigFile(const std::string& path);

/// Consistency checks shared by the loader and ArmDriver (ids unique per bus, ranges valid,
/// ratios > 0, direction +-1, deadline below the period). Throws std::invalid_argument.
void validate(const ArmDriverConfig& config, const std::string& where = "arm");

/// Path of drivers/arm/panda_sim_arm.yaml under $COSMIK_DATA_DIR if set, else the source tree.
[[nodiscard]] std::string defaultSimArmYaml();

}  // namespace cosmik::arm
