#pragma once
// Drives a running cosmikd through a pick-and-place sequence over LCM and watches it: sends each
// goal once the previous one is reached, records the arm (robot_state_t) against the true human
// geometry (the noise-free capsules cosmik-human publishes on its truth channel) and the
// daemon's reports (plan_t, status_t), and summarises: goals reached, minimum clearance, planning
// time percentiles, missed cycles, collisions.
#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <lcm/lcm-cpp.hpp>

#include "lcmtypes/operator_mac.hpp"

#include "cosmik/human_capsules_t.hpp"
#include "cosmik/plan_t.hpp"
#include "cosmik/robot_state_t.hpp"
#include "cosmik/status_t.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/clearance_probe.hpp"
#include "tools/pick_place/cell.hpp"

namespace cosmik::pick_place {

/// Joint speed (norm) below which the arm counts as at rest. [rad/s]
inline constexpr double kArmAtRest_rad_s = 0.05;
/// "Near the person": the TCP within this of a (true) human capsule's surface. ISO 10218's
/// reduced speed applies there. [m]
inline constexpr double kNearPerson_m = 0.20;

struct RunOptions {
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string goal_channel = "COSMIK_GOAL";
  std::string command_channel = "COSMIK_COMMAND";
  std::string status_channel = "COSMIK_STATUS";
  std::string state_channel = "COSMIK_ROBOT_STATE";
  std::string plan_channel = "COSMIK_PLAN";
  std::string truth_channel = "COSMIK_HUMAN_TRUTH";
  std::string key_file = "/etc/cosmik/operator.key";  ///< the operator key goals are signed with
  double goal_timeout_s = 40.0;   ///< per goal
  double ready_timeout_s = 20.0;  ///< for the daemon to report PHASE_RUNNING
  std::int64_t first_goal_id = 1;
  std::string timeline_csv;       ///< t, clearance, TCP and joint speed, goal, mode, human age, refused plans, plan clearance (empty: none)
  bool progress = true;           ///< one line per event and a line per second on stdout
  /// An operator who clears a contact (sends RESUME) this long after cosmikd reports it latched,
  /// and again each time as long as it stays or comes back (< 0: never; the contact waits). [s]
  double resume_after_contact_s = -1.0;
  /// After a goal is reached, the next one is sent this much later (the grasp or the release). [s]
  double dwell_s = 0.0;
  /// Called with the goal's index (0-based) when a goal is sent for the first time.
  std::function<void(std::size_t)> on_goal_sent;
};

struct RunSummary {
  int goals_reached = 0;
  int goals_total = 0;
  double min_clearance_cm = 0.0;        ///< smallest true robot-human clearance seen (inf: no human seen)
  bool collided = false;                ///< clearance < 0 at some robot_state sample
  /// The same over the samples where the arm moved (joint speed >= kArmAtRest_rad_s): contact
  /// the arm made, as opposed to a person walking into an arm at rest.
  double min_clearance_moving_cm = 0.0;
  bool collided_while_moving = false;
  double plan_ms_p50 = 0.0, plan_ms_p99 = 0.0;  ///< over every plan_t received
  std::int64_t missed_cycles = 0;       ///< torque-loop cycles missed, from the last status_t
  std::int64_t can_missed_replies = 0;
  std::int64_t state_samples = 0;
  std::int64_t human_frames = 0;
  double duration_s = 0.0;
  /// Largest TCP speed (J(q) v of the measured state) while the TCP was within kNearPerson_m of
  /// the person; 0 when it never was. [m/s]
  double max_tcp_speed_near_person_m_s = 0.0;
  /// The same while any part of the arm was within kNearPerson_m of the person. [m/s]
  double max_tcp_speed_arm_near_person_m_s = 0.0;
  /// The daemon's speed and separation monitoring (robot_state_t): the smallest separation it
  /// saw, the protective separation at that moment, and the smallest speed scale. [m]
  double min_separation_m = std::numeric_limits<double>::infinity();
  double protective_separation_at_min_m = 0.0;
  double min_speed_scale = 1.0;
  std::int64_t contacts = 0;            ///< detected by the daemon, from the last status_t
  /// Per goal reached, in order: from its first sending to cosmikd's GOAL_REACHED. [s]
  std::vector<double> goal_times_s;
  std::int64_t resumes_sent = 0;        ///< RESUMEs sent to clear a contact (RunOptions::resume_after_contact_s)
  /// Every latched fault cosmikd reported (status_t.fault_text), each once, in order of appearance.
  std::vector<std::string> faults;
  std::string black_box_path;           ///< the daemon's newest black-box log ("" none)
  std::string failure;                  ///< why the run did not reach every goal ("" when it did)
};

class PickPlaceRun {
 public:
  PickPlaceRun(const model::RobotDescription& robot, RunOptions options);

  /// Blocks until every goal is reached, one times out or is abandoned, or `stop` is set.
  RunSummary run(const std::vector<PickPlaceGoal>& goals, const std::atomic<bool>& stop);

 private:
  void onState(const lcm::ReceiveBuffer*, const std::string&);
  void onStatus(const lcm::ReceiveBuffer*, const std::string&);
  void onPlan(const lcm::ReceiveBuffer*, const std::string&);
  void onTruth(const lcm::ReceiveBuffer*, const std::string&);
  void sendGoal(const PickPlaceGoal& goal, std::int64_t id);
  void sendCommand(std::int8_t command);
  /// Sends RESUME when a contact has been latched for RunOptions::resume_after_contact_s.
  void resumeAfterContact(double now_s, RunSummary& s);
  void pump(double seconds);

  const model::RobotDescription& robot_;
  RunOptions options_;
  lcm::LCM lcm_;
  lcmtypes::OperatorSigner signer_;
  mppi::ClearanceProbe probe_;
  mppi::Scene human_;
  bool have_human_ = false;
  std::optional<status_t> status_;
  std::vector<double> plan_ms_;
  std::vector<std::string> faults_;
  double contact_since_s_ = -1.0;  ///< when the latched contact was first seen or last resumed (< 0: none)
  /// Of the newest plan_t: its least predicted clearance to the (inflated) obstacles and the
  /// fraction of its rollouts that violated a constraint, for the timeline.
  double plan_min_clearance_m_ = std::numeric_limits<double>::quiet_NaN();
  double plan_terminated_fraction_ = std::numeric_limits<double>::quiet_NaN();
  double min_clearance_m_;
  double min_clearance_moving_m_;
  bool collided_ = false;
  bool collided_moving_ = false;
  std::int64_t states_ = 0, human_frames_ = 0;
  int goal_index_ = -1;
  std::int64_t t0_us_ = 0;
  double max_tcp_speed_near_person_m_s_ = 0.0;
  double max_tcp_speed_arm_near_person_m_s_ = 0.0;
  double min_separation_m_ = std::numeric_limits<double>::infinity();
  double protective_separation_at_min_m_ = 0.0;
  double min_speed_scale_ = 1.0;
  std::vector<Eigen::Isometry3d> X_world_body_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J_world_tcp_;
  std::FILE* csv_ = nullptr;
};

}  // namespace cosmik::pick_place
