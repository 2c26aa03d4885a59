// candump-check: decodes a `candump -L` recording of the arm's bus with the project's motor codec
// and checks it (tests/hil/bus_trace_check.hpp). Prints the figures as KEY=VALUE lines and one
// "check NAME ok|FAIL" line per check; exit 0 when every check passed, 1 otherwise, 2 on bad
// input (unreadable files, malformed lines).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "drivers/arm/arm_driver_config.hpp"
#include "tests/hil/bus_trace_check.hpp"
#include "tests/hil/candump_log.hpp"

int main(int argc, char** argv) {
  using namespace cosmik;
  CLI::App app{"Check a candump -L recording of the arm's CAN traffic against the MIT-mode protocol"};
  std::string config_path, log_path;
  bool expect_bus_off = false;
  app.add_option("--config", config_path, "YAML with the `arm` section (cosmikd or cosmik-simarm config)")->required();
  app.add_option("--log", log_path, "candump -L recording")->required();
  app.add_flag("--expect-bus-off", expect_bus_off, "the recording holds a bus-off error frame the daemon must react to");
  CLI11_PARSE(app, argc, argv);

  std::vector<hil::LoggedFrame> frames;
  long long recording_drops = 0;  // frames candump's socket lost (candump -d): the recording has gaps
  arm::ArmDriverConfig config;
  try {
    config = arm::loadArmDriverConfigFile(config_path);
    std::ifstream in(log_path);
    if (!in) throw std::runtime_error(log_path + ": cannot be read");
    std::string line, why;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.empty()) continue;
      if (line.rfind("DROPCOUNT:", 0) == 0) {  // "DROPCOUNT: dropped N CAN frames on 'vcan0' socket ..."
        recording_drops += std::atoll(line.c_str() + line.find("dropped") + 7);
        continue;
      }
      auto f = hil::parseCandumpLine(line, &why);
      if (!f) throw std::runtime_error(log_path + ":" + std::to_string(n) + ": " + why + ": " + line);
      frames.push_back(std::move(*f));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "candump-check: %s\n", e.what());
    return 2;
  }

  // Time order, not arrival order: with several CPUs vcan's loopback may hand candump a reply
  // before the command it answers (per-CPU receive queues); the timestamps are taken at sending.
  std::stable_sort(frames.begin(), frames.end(),
                   [](const hil::LoggedFrame& a, const hil::LoggedFrame& b) { return a.t_s < b.t_s; });
  const hil::BusTraceReport r = hil::checkBusTrace(frames, config);
  const int dof = static_cast<int>(config.motors.size());
  std::printf("frames_seen=%lld\ncommands=%lld\nreplies=%lld\ncycles=%lld\nincomplete_cycles=%lld\nmixed_cycles=%lld\n"
              "missed_replies=%lld\nlate_replies=%lld\nunmatched_replies=%lld\nundecodable=%lld\nunknown_frames=%lld\n"
              "zeroing_frames=%lld\nmotors_enabled=%d\nerror_frames=%lld\nbus_off_frames=%lld\n"
              "cycles_bus_off_to_disable=%lld\nactive_commands_while_disabled=%lld\n",
              static_cast<long long>(r.frames_seen), static_cast<long long>(r.commands), static_cast<long long>(r.replies),
              static_cast<long long>(r.cycles), static_cast<long long>(r.incomplete_cycles),
              static_cast<long long>(r.mixed_cycles), static_cast<long long>(r.missed_replies),
              static_cast<long long>(r.late_replies), static_cast<long long>(r.unmatched_replies),
              static_cast<long long>(r.undecodable), static_cast<long long>(r.unknown_frames),
              static_cast<long long>(r.zeroing_frames), r.motors_enabled, static_cast<long long>(r.error_frames),
              static_cast<long long>(r.bus_off_frames), static_cast<long long>(r.cycles_bus_off_to_disable),
              static_cast<long long>(r.active_commands_while_disabled));
  std::printf("disable_retry_cycles=%lld\nrecording_drops=%lld\n", static_cast<long long>(r.disable_retry_cycles),
              recording_drops);
  for (const std::string& n : r.notes) std::printf("note: %s\n", n.c_str());
  bool ok = true;
  const auto check = [&ok](const char* name, bool pass) {
    std::printf("check %s %s\n", name, pass ? "ok" : "FAIL");
    ok = ok && pass;
  };
  // Gaps in the recording would show up as protocol errors that the bus never had.
  check("recording_complete", recording_drops == 0);
  check("protocol", r.protocolOk(dof));
  if (expect_bus_off) check("bus_off_then_disabled_and_passive", r.busOffOk() && r.active_commands_while_disabled == 0);
  return ok ? 0 : 1;
}
