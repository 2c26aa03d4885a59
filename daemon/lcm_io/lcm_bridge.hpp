#pragma once
// The daemon's LCM thread: receives human capsules or keypoints, scenes, goals and commands,
// validates each (rejections counted and the reason kept; the last good value stays), feeds the
// planner's triple buffers and the supervisor's command queue, and publishes robot_state_t from
// the torque loop's telemetry ring at a fixed rate, plan_t after every planning step, status_t
// at the planner rate and, when lcm.rollouts_rate_hz asks for them, rollouts_t. Every telemetry
// sample also goes into the black box (black_box.hpp), which writes a log file after a fault or
// a contact.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <lcm/lcm-cpp.hpp>

#include "daemon/config/daemon_config.hpp"
#include "daemon/human_input/capsule_builder.hpp"
#include "daemon/inputs/keypoint_capsules.hpp"
#include "daemon/inputs/human_feed.hpp"
#include "daemon/inputs/human_sources.hpp"
#include "daemon/inputs/input_frames.hpp"
#include "daemon/inputs/operator_gate.hpp"
#include "daemon/lcm_io/black_box.hpp"
#include "daemon/lcm_io/latency_window.hpp"
#include "daemon/lcm_io/lcm_input_filter.hpp"
#include "daemon/lcm_io/operator_command.hpp"
#include "daemon/planner_loop/plan_report.hpp"
#include "daemon/planner_loop/rollout_sample.hpp"
#include "daemon/torque_loop/telemetry_sample.hpp"
#include "drivers/arm/arm_io.hpp"
#include "lcmtypes/operator_mac.hpp"
#include "rt/periodic_loop.hpp"
#include "rt/triple_buffer.hpp"

namespace cosmik {
struct status_t;
struct human_capsules_t;
struct operator_auth_t;
}

namespace cosmik::daemon {

/// status_t.PHASE_* values.
enum class DaemonPhase : std::int8_t { kStarting = 0, kRunning = 1, kShuttingDown = 2 };

struct LcmBridgePorts {
  HumanFeed& human_out;  ///< to the planner and the torque loop
  rt::TripleBuffer<SceneFrame>& scene_out;
  rt::TripleBuffer<GoalFrame>& goal_out;
  OperatorQueue& commands_out;
  TelemetryRing& telemetry_in;
  rt::TripleBuffer<PlanReport>& reports_in;
  rt::TripleBuffer<RolloutSample>& rollouts_in;  ///< published as rollouts_t (lcm.rollouts_rate_hz)
  const rt::PeriodicLoop& torque_periodic;       ///< its statistics are readable from any thread
  const arm::ArmIo& arm;                         ///< health() only (thread-safe counters)
  const std::atomic<DaemonPhase>& phase;
};

/// Input rejections since start, per message type (status_t counters).
struct RejectionCounters {
  std::uint64_t human_capsules = 0, human_keypoints = 0, scenes = 0, goals = 0, commands = 0;
  std::uint64_t undecodable = 0;  ///< wire check failed (also counted in the type's counter)
  std::uint64_t foreign = 0;      ///< refused for their origin or as fragments (also counted in the channel's type)
};

class LcmBridge {
 public:
  /// Opens LCM at config.lcm.url, subscribes and confines what LCM receives to this host and the
  /// configured interfaces and peers (lcm_input_filter.hpp); goals, scenes and commands must be
  /// signed with `operator_key`. Throws std::runtime_error when LCM cannot be initialised (bad
  /// URL, no multicast route) or confined.
  LcmBridge(const DaemonConfig& config, LcmBridgePorts ports, const lcmtypes::OperatorKey& operator_key);
  ~LcmBridge();

  /// Runs until requestStop(). LCM thread only.
  void run();
  void requestStop() noexcept { stop_.store(true, std::memory_order_release); }

  /// Publishes one status_t now. LCM thread, or after run().
  void publishStatus();
  /// The last word on shutdown, after the torque thread ended: the newest robot state (so an
  /// observer sees the final DISABLED) and a status_t. After run() only.
  void publishFinal();

  /// Counters so far (LCM thread, or after run()).
  [[nodiscard]] const RejectionCounters& rejections() const { return rejections_; }
  [[nodiscard]] const std::string& lastRejection() const { return last_rejection_; }

 private:
  void onHumanCapsules(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onHumanKeypoints(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onScene(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onGoal(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void onCommand(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void reject(std::uint64_t& counter, const std::string& channel, const std::string& reason);
  /// Counts and reports the datagrams the input filter refused (a bounded number per call).
  void drainForeign();
  /// Checks a human frame's source, moves its capture time onto this host's clock and checks it;
  /// "" when it may go on (then `follow` says whether the planner uses it).
  std::string admitHuman(human_capsules_t& caps, ReceiveTime now, bool& follow);
  /// The operator gate for a goal, scene or command received in `rbuf`.
  std::string admitOperator(const lcm::ReceiveBuffer* rbuf, const std::string& channel, const operator_auth_t& auth,
                            std::int64_t utime_us, ReceiveTime now);

  void drainTelemetry();
  void publishRobotState();
  void publishPlan(const PlanReport& report);
  void publishRollouts(const RolloutSample& sample);
  [[nodiscard]] std::int64_t wallUs(std::int64_t monotonic_ns) const;

  const DaemonConfig& config_;
  LcmBridgePorts ports_;
  lcm::LCM lcm_;
  std::atomic<bool> stop_{false};
  std::unique_ptr<ForeignDatagrams> foreign_;
  bool armed_ = false;  ///< false until the input filter is attached: messages before are dropped
  OperatorGate operator_gate_;
  HumanSources human_sources_;

  human_input::CapsuleBuilder body_builder_;
  KeypointScratch keypoint_scratch_;
  std::unique_ptr<HumanFrame> human_scratch_;
  std::unique_ptr<SceneFrame> scene_scratch_;

  RejectionCounters rejections_;
  std::string last_rejection_;
  std::int64_t last_human_capture_ns_ = -1, last_scene_ns_ = -1, last_goal_ns_ = -1;

  TelemetrySample latest_{};
  bool have_telemetry_ = false;
  std::int64_t next_state_ns_ = 0, next_status_ns_ = 0;
  std::int64_t state_sequence_ = 0, status_sequence_ = 0;
  std::uint64_t last_plan_sequence_ = 0;
  PlanReport report_{};
  bool have_report_ = false;
  std::vector<double> plan_times_s_;   ///< ring of recent compute times
  std::size_t plan_times_next_ = 0;
  LatencyWindow latency_window_;
  LatencyWindowStats latency_{};
  std::int64_t next_latency_window_ns_ = 0;
  BlackBox black_box_;  ///< fed every drained sample
};

}  // namespace cosmik::daemon
