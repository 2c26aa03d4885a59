// cosmik-simarm: the MuJoCo arm behind the motors' CAN protocol, for driver and daemon tests
// without hardware.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "drivers/arm/arm_driver_config.hpp"
#include "drivers/arm/joint_motor_fit.hpp"
#include "drivers/arm/make_bus.hpp"
#include "drivers/sim/mujoco_arm.hpp"
#include "drivers/sim/plant_yaml.hpp"
#include "planner/model/robot_description.hpp"
#include "rt/spsc_ring.hpp"
#include "rt/thread_setup.hpp"
#include "tools/simarm/contact_log.hpp"
#include "tools/simarm/encoder_faults.hpp"
#include "tools/simarm/sim_motor_bus.hpp"

namespace {

cosmik::simarm::SimMotorBus* g_sim = nullptr;

extern "C" void onSignal(int) {
  if (g_sim != nullptr) g_sim->requestStop();
}

extern "C" void onArmFaults(int) {
  if (g_sim != nullptr) g_sim->armFaults();
}

extern "C" void onHeldOffLogRequest(int) {
  if (g_sim != nullptr) g_sim->requestHeldOffLog();
}

Eigen::VectorXd parseQ0(const std::string& s, const cosmik::model::RobotDescription& robot) {
  const int dof = robot.model.dof();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(dof);
  if (s == "zero") return q;
  if (s == "ready") return robot.ready_pose_rad;
  std::vector<double> v;
  std::size_t pos = 0;
  while (pos <= s.size()) {
    const std::size_t comma = s.find(',', pos);
    const std::string angle = s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    std::size_t used = 0;
    try {
      v.push_back(std::stod(angle, &used));
    } catch (const std::logic_error&) {
      used = std::string::npos;
    }
    if (used != angle.size() || !std::isfinite(v.back()))
      throw std::invalid_argument("--q0 " + s + ": '" + angle + "' is not an angle [rad]");
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (static_cast<int>(v.size()) != dof)
    throw std::invalid_argument("--q0: expected ready, zero or " + std::to_string(dof) + " comma-separated angles");
  for (int i = 0; i < dof; ++i) q[i] = v[static_cast<std::size_t>(i)];
  return q;
}

/// --obstacle box:CX,CY,CZ,HX,HY,HZ: an axis-aligned box, centre and half extents, world frame. [m]
cosmik::geometry::Box parseObstacle(const std::string& s) {
  const std::string usage = "--obstacle " + s + ": expected box:CX,CY,CZ,HX,HY,HZ (metres, world frame)";
  if (s.rfind("box:", 0) != 0) throw std::invalid_argument(usage);
  static const char* const kFields[] = {"CX", "CY", "CZ", "HX", "HY", "HZ"};
  double v[6];
  std::size_t pos = 4;
  for (int i = 0; i < 6; ++i) {
    const std::size_t comma = s.find(',', pos);
    if ((comma == std::string::npos) != (i == 5)) throw std::invalid_argument(usage + ", got a wrong number of fields");
    const std::string field = s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    v[i] = std::strtod(field.c_str(), &end);
    if (field.empty() || end != field.c_str() + field.size() || !std::isfinite(v[i]))
      throw std::invalid_argument("--obstacle " + s + ": " + kFields[i] + ": '" + field + "' is not a number");
    if (i >= 3 && v[i] <= 0.0) throw std::invalid_argument("--obstacle " + s + ": " + kFields[i] + ": must be > 0");
    pos = comma + 1;
  }
  cosmik::geometry::Box box;
  box.X_frame_box.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  box.half_extents = Eigen::Vector3d(v[3], v[4], v[5]);
  return box;
}


}  // namespace

int main(int argc, char** argv) {
  using namespace cosmik;
  CLI::App app{"MuJoCo arm on a CAN bus: each joint answers as a Damiao MIT-mode motor"};
  std::vector<std::string> bus_uris;
  std::string config_path = arm::defaultSimArmYaml();
  std::string robot_yaml;
  std::string q0;
  double seconds = 0.0;
  int comm_timeout_ms = 50;
  double drop_rate = 0.0;
  double reply_delay_ms = 0.0;
  int dead_motor = 0;
  std::vector<std::string> fault_motors;
  std::vector<std::string> encoder_jumps, encoder_freezes, pushes;
  double bus_off_after = -1.0;
  double flood_hz = 0.0;
  double second_master_at = -1.0;
  unsigned long seed = 1;
  int fifo_priority = 0;
  std::vector<int> cpus;
  bool brakes = false;
  bool faults_on_sigusr1 = false;
  std::string held_off_log;
  std::vector<std::string> obstacles;
  std::string contact_log;
  app.add_option("--bus", bus_uris,
                 "bus per configured bus, in order: socketcan:IFACE, loopback:NAME:INDEX/COUNT")->required();
  app.add_option("--config", config_path, "arm driver YAML (motors, ids, ranges)");
  app.add_option("--robot", robot_yaml, "robot YAML (default: the Panda)");
  app.add_option("--q0", q0,
                 "initial pose: ready (the robot's ready_pose_rad), zero or comma-separated angles [rad]; default: "
                 "the config's plant.q0_rad, else ready");
  app.add_option("--seconds", seconds, "run time, 0 = until SIGTERM/SIGINT");
  app.add_option("--comm-timeout-ms", comm_timeout_ms, "motor disables itself after this silence")->check(CLI::PositiveNumber);
  app.add_option("--drop-rate", drop_rate, "probability a frame is lost (each direction)")->check(CLI::Range(0.0, 1.0));
  app.add_option("--reply-delay-ms", reply_delay_ms, "delay before every reply")->check(CLI::NonNegativeNumber);
  app.add_option("--dead-motor", dead_motor, "joint number (1-based) that never answers");
  app.add_option("--fault-motor", fault_motors, "J:CODE, joint number (1-based) reporting Damiao error CODE (e.g. 3:0xA)");
  app.add_option("--bus-off-after", bus_off_after, "stop all traffic after S seconds (from SIGUSR1 with --faults-on-sigusr1)");
  app.add_option("--flood-hz", flood_hz,
                 "another node floods the bus with this many frames/s: foreign ids, replies of motors that do not "
                 "exist, and every tenth a real reply id with a wrong length")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--second-master-at-s", second_master_at,
                 "after S seconds another master commands every motor (a passive MIT command every 10 ms), "
                 "which the motors obey")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--encoder-jump", encoder_jumps,
                 "J:AT_S:RAD, from AT_S seconds on joint J (1-based) reports its position offset by RAD [rad]; "
                 "the arm moves on unchanged");
  app.add_option("--encoder-freeze", encoder_freezes,
                 "J:AT_S, from AT_S seconds on joint J (1-based) keeps reporting the position it had then; "
                 "velocity, torque and the arm go on");
  app.add_option("--push", pushes,
                 "BODY:FX,FY,FZ:AT_S:DURATION_S, from AT_S seconds on a force (world frame [N]) pushes the link "
                 "BODY at its frame's origin for DURATION_S seconds, as a person with a stick; repeatable");
  app.add_flag("--faults-on-sigusr1", faults_on_sigusr1,
               "the injected faults (drop rate, delay, dead/fault motor, bus-off, flood, second master, encoder "
               "jump/freeze, pushes) begin at SIGUSR1, not at start; their times count from it");
  app.add_option("--seed", seed, "seed of the frame-drop generator");
  app.add_option("--held-off-log", held_off_log,
                 "write when this process was held off the CPU to FILE on exit and on SIGUSR2");
  app.add_option("--obstacle", obstacles,
                 "box:CX,CY,CZ,HX,HY,HZ, a static box (centre, half extents [m], world frame) the arm's capsules "
                 "make MuJoCo contacts with; repeatable");
  app.add_option("--contact-log", contact_log,
                 "write t_s,force_N,monotonic_ns (plant time [s], contact force on the arm [N], CLOCK_MONOTONIC [ns]) "
                 "to FILE for every step in contact");
  app.add_flag("--brakes", brakes, "holding brakes on every joint while its motor gives no torque (else a disabled arm falls)");
  app.add_option("--fifo-priority", fifo_priority,
                 "run the motors at this SCHED_FIFO priority (1..99) when permitted, so that the simulated "
                 "hardware is not held off the CPU more than real motors are; 0: SCHED_OTHER")
      ->check(CLI::Range(0, 99));
  app.add_option("--cpus", cpus,
                 "run the motors on these CPUs only; on the torque thread's CPU at a higher priority, the "
                 "simulated motors answer at once and a stall of that CPU holds off both together, as it "
                 "never holds off a real motor's controller alone")
      ->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);

  try {
    arm::ArmDriverConfig config = arm::loadArmDriverConfigFile(config_path);
    if (bus_uris.size() != config.buses.size())
      throw std::invalid_argument(config_path + " has " + std::to_string(config.buses.size()) + " buses, --bus given " +
                                  std::to_string(bus_uris.size()) + " times");
    const std::string yaml = robot_yaml.empty() ? model::defaultRobotYaml() : robot_yaml;
    const model::RobotDescription desc = model::loadRobotDescription(yaml);
    arm::checkJointLimitsFitMotors(config, desc.model, config_path + ": arm");
    // The plant beyond the URDF and the starting pose: the config's `plant` map.
    sim::PlantConfig plant_config = sim::loadPlantConfigFile(config_path, desc.model.dof());
    for (const std::string& o : obstacles) plant_config.contacts.obstacles.push_back(parseObstacle(o));
    if (!plant_config.contacts.obstacles.empty()) plant_config.contacts.capsules = desc.capsules;
    if (!contact_log.empty() && obstacles.empty()) throw std::invalid_argument("--contact-log needs an --obstacle");
    sim::MujocoArm plant(desc.urdf_path, desc.model, plant_config);
    if (q0.empty() && !plant_config.q0_rad.empty())
      plant.reset(Eigen::Map<const Eigen::VectorXd>(plant_config.q0_rad.data(), plant.dof()));
    else
      plant.reset(parseQ0(q0.empty() ? "ready" : q0, desc));

    simarm::SimArmOptions options;
    options.comm_timeout = std::chrono::milliseconds(comm_timeout_ms);
    options.brakes = brakes;
    options.drop_rate = drop_rate;
    options.reply_delay = std::chrono::microseconds(static_cast<long>(reply_delay_ms * 1000.0));
    options.dead_motor = dead_motor - 1;
    options.bus_off_after_s = bus_off_after;
    options.flood_hz = flood_hz;
    options.second_master_after_s = second_master_at;
    options.seed = seed;
    options.faults_on_request = faults_on_sigusr1;
    options.held_off_log_path = held_off_log;
    const auto checkJoint = [&](const char* option, const std::string& text, int joint) {
      if (joint >= plant.dof())
        throw std::invalid_argument(std::string(option) + " " + text + ": no joint " + std::to_string(joint + 1) +
                                    " (the arm has " + std::to_string(plant.dof()) + ")");
    };
    for (const std::string& e : encoder_jumps) {
      options.encoder_jumps.push_back(simarm::parseEncoderJump(e));
      checkJoint("--encoder-jump", e, options.encoder_jumps.back().joint);
    }
    for (const std::string& e : encoder_freezes) {
      options.encoder_freezes.push_back(simarm::parseEncoderFreeze(e));
      checkJoint("--encoder-freeze", e, options.encoder_freezes.back().joint);
    }
    for (const std::string& p : pushes) options.pushes.push_back(simarm::parsePush(p));
    for (const std::string& f : fault_motors) {
      const auto colon = f.find(':');
      if (colon == std::string::npos) throw std::invalid_argument("--fault-motor " + f + ": expected J:CODE");
      try {
        options.fault_codes.emplace_back(std::stoi(f.substr(0, colon)) - 1,
                                         static_cast<std::uint8_t>(std::stoul(f.substr(colon + 1), nullptr, 0)));
      } catch (const std::logic_error&) {
        throw std::invalid_argument("--fault-motor " + f + ": expected J:CODE, e.g. 3:0xA");
      }
    }
    std::vector<std::unique_ptr<can::CanBus>> buses;
    for (std::size_t b = 0; b < bus_uris.size(); ++b) {
      config.buses[b].uri = bus_uris[b];
      buses.push_back(arm::makeBus(bus_uris[b], config.buses[b].fd()));
      if (bus_uris[b].rfind("inprocess:", 0) == 0) options.bus_off_media.push_back(arm::inProcessMedium(bus_uris[b].substr(10)));
    }
    simarm::SimMotorBus sim(config, std::move(buses), plant, options);
    std::unique_ptr<cosmik::simarm::ContactLog> contacts;
    if (!obstacles.empty()) {
      contacts = std::make_unique<cosmik::simarm::ContactLog>(contact_log);
      plant.setStepObserver(&cosmik::simarm::ContactLog::onStep, contacts.get());
    }
    if (fifo_priority > 0 || !cpus.empty()) {
      rt::ThreadConfig tc;
      tc.fifo_priority = fifo_priority;
      tc.cpu_affinity = cpus;
      for (const std::string& w : rt::configureCurrentThread(tc, rt::RealtimePolicy::kIgnore))
        std::fprintf(stderr, "cosmik-simarm: warning: %s\n", w.c_str());
    }
    g_sim = &sim;
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGTERM, &sa, nullptr);
    sigaction(SIGINT, &sa, nullptr);
    sa.sa_handler = onArmFaults;
    sigaction(SIGUSR1, &sa, nullptr);
    sa.sa_handler = onHeldOffLogRequest;
    sigaction(SIGUSR2, &sa, nullptr);
    sim.run(std::chrono::nanoseconds(static_cast<long>(seconds * 1e9)));
    g_sim = nullptr;
    std::printf("%s\n", sim.summary().c_str());
    if (contacts) {
      plant.setStepObserver(nullptr, nullptr);
      contacts->finish();
      std::printf("%s\n", contacts->summary().c_str());
    }
    if (!sim.writeHeldOffLog()) throw std::runtime_error("--held-off-log: cannot write " + held_off_log);
    std::fflush(stdout);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-simarm: %s\n", e.what());
    return 1;
  }
}
