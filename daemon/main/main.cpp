// cosmikd: the COSMIK-MPPI control daemon. `cosmikd --config FILE` (systemd/cosmikd.yaml
// documents every key).
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "daemon/config/daemon_config.hpp"
#include "daemon/lcm_io/lcm_input_filter.hpp"
#include "daemon/supervisor/cosmikd.hpp"
#include "lcmtypes/operator_mac.hpp"

int main(int argc, char** argv) {
  using namespace cosmik::daemon;
  CLI::App app{"cosmikd: COSMIK-MPPI control daemon (1 kHz torque loop on CAN, MPPI planner, LCM I/O)"};
  std::string config_path = "/etc/cosmik/cosmikd.yaml";
  bool require_rt = false;
  bool check_only = false;
  app.add_option("--config", config_path, "YAML configuration")->capture_default_str();
  app.add_flag("--require-rt", require_rt, "missing real-time permission is fatal (overrides require_rt: false)");
  app.add_flag("--check-config", check_only, "load and check the configuration, print a summary, exit");
  app.set_version_flag("--version", "cosmikd " COSMIK_VERSION);
  CLI11_PARSE(app, argc, argv);

  DaemonConfig config;
  try {
    config = loadDaemonConfig(config_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmikd: configuration refused: %s\n", e.what());
    return kExitBadConfig;
  }
  if (require_rt) config.require_rt = true;
  if (check_only) {
    // What start-up would refuse besides the file itself: the key, the LCM url, the named interfaces.
    try {
      static_cast<void>(cosmik::lcmtypes::loadOperatorKey(config.operator_channel.key_file, /*require_private=*/true));
      static_cast<void>(parseLcmUrl(config.lcm.url));
      static_cast<void>(resolveOrigins(config.lcm));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "cosmikd: configuration refused: %s: %s\n", config_path.c_str(), e.what());
      return kExitBadConfig;
    }
    std::printf("%s: ok (robot %s, %zu motors on %zu bus(es), K=%d T=%d dt=%.3f s, LCM %s, input from this host%s%s, operator key %s)\n",
                config_path.c_str(), config.robot_yaml.c_str(), config.arm.motors.size(), config.arm.buses.size(),
                config.planner.samples, config.planner.horizon, config.planner.dt_s, config.lcm.url.c_str(),
                config.lcm.accept_interfaces.empty() ? "" : " and named interfaces",
                config.lcm.accept_peers.empty() ? "" : " and named peers", config.operator_channel.key_file.c_str());
    return kExitOk;
  }
  Cosmikd daemon(std::move(config));
  return daemon.run();
}
