#include "tests/integration/fault_row.hpp"

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <thread>

#include "tests/support/host_stall.hpp"

namespace cosmik::test {

using namespace std::chrono_literals;

FaultRow::FaultRow() : robot_(model::loadRobotDescription(model::defaultRobotYaml())) {}

FaultRow::~FaultRow() {
  if (pick_place_) pick_place_->stop(SIGTERM, 2s);
}

std::pair<std::string, std::string> FaultRow::appendConfig(const std::string& yaml) {
  return {"require_rt: false", "require_rt: false\n" + yaml};
}

void FaultRow::startMoving(const std::string& name, const StackOptions& options, double speed_rad_s) {
  name_ = name;
  waitForAQuietHost(HostStall::kQuietShare, std::chrono::seconds(30));
  stack_ = std::make_unique<DaemonStack>(name, options);
  obs_ = std::make_unique<DaemonObserver>();
  t_start_ = DaemonObserver::now();
  if (!running(*obs_)) abortRow("cosmikd never reported PHASE_RUNNING");
  pick_place_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{binary("cosmik-pick-place"), "--key-file", stack_->keyFile(), "--json", (stack_->dir() / "summary.json").string(),
                               "--timeline", (stack_->dir() / "timeline.csv").string(), "--goal-timeout-s", std::to_string(kGoalTimeout_s)},
      (stack_->dir() / "pick_place.log").string());
  if (!waitForMotion(*obs_, speed_rad_s, 20s))
    abortRow("the arm never moved faster than " + std::to_string(speed_rad_s) + " rad/s");
}

void FaultRow::abortRow(const std::string& why) {
  ADD_FAILURE() << why << "\n" << logs();
  throw std::runtime_error("fault row " + name_ + " aborted: " + why);
}

void FaultRow::tearDownStack() {
  if (pick_place_) pick_place_->stop(SIGTERM, 2s);
  pick_place_.reset();
  obs_.reset();
  stack_.reset();
}

double FaultRow::armSimFaults() {
  ::kill(stack_->simarm().pid(), SIGUSR1);
  return DaemonObserver::now();
}

nlohmann::json FaultRow::pickPlaceSummary(std::chrono::seconds timeout) {
  if (!pick_place_->waitFor(timeout).has_value()) pick_place_->stop(SIGTERM, 5s);
  std::ifstream in(stack_->dir() / "summary.json");
  if (!in) {
    ADD_FAILURE() << "cosmik-pick-place wrote no summary\n" << logs();
    return {};
  }
  return nlohmann::json::parse(in);
}

bool FaultRow::repeatAfterAHostStall(int attempt, const nlohmann::json& summary, bool spoilt) {
  const HostStall h = hostStallBehindTheFault(*stack_, *obs_, kMissedReplyLimit, t_start_);
  if (!h.faulted) {
    spoilt = spoilt || (summary.is_object() && (summary.value("goals_reached", 0) != 3 ||
                                                summary.value("collided_while_moving", false)));
    if (!h.starved || !spoilt) return false;
  }
  const bool repeat = h.stalled && attempt < kAttempts;
  std::printf("attempt %d: %s: %s\n", attempt, h.text.c_str(),
              repeat ? "a host stall, repeated" : h.stalled ? "a host stall, but the last attempt" : "no host stall explains it");
  std::fflush(stdout);
  if (repeat) tearDownStack();
  return repeat;
}

Attempt FaultRow::attemptUntilItStands(const std::function<void(Attempt&)>& attempt) {
  Attempt a;
  repeatWhileAHostStallSpoils(kAttempts, [&](int number) {
    a = Attempt{};
    a.number = number;
    attempt(a);
    if (HasFatalFailure()) throw std::runtime_error("fault row " + name_ + " ended by a fatal assertion");
    if (!a.stands && repeatAfterAHostStall(number, a.summary, a.spoilt)) return true;
    if (a.repeat_because.empty() || number >= kAttempts) return false;
    std::printf("attempt %d: %s, repeated\n", number, a.repeat_because.c_str());
    std::fflush(stdout);
    tearDownStack();
    return true;
  });
  return a;
}

double FaultRow::timeWhen(const std::function<bool(const status_t&)>& pred, std::chrono::milliseconds timeout) {
  return obs_->waitForStatus(pred, timeout) ? DaemonObserver::now() : -1.0;
}

RowMargins FaultRow::expectInvariants(const nlohmann::json& summary, const std::string& reaction, double daemon_end_s) {
  RowMargins m;
  m.min_limit_margin_rad = std::numeric_limits<double>::infinity();
  const std::vector<StateRecord> states = obs_->states();
  EXPECT_GT(states.size(), 50u) << "too few robot states to judge the row";
  const int dof = robot_.model.dof();
  for (const StateRecord& s : states) {
    for (int j = 0; j < dof && j < static_cast<int>(s.q_rad.size()); ++j) {
      const model::JointLimits& l = robot_.model.joints[static_cast<std::size_t>(j)].limits;
      const double q = s.q_rad[static_cast<std::size_t>(j)];
      const double margin = std::min(q - l.q_min_rad, l.q_max_rad - q);
      if (margin < m.min_limit_margin_rad) {
        m.min_limit_margin_rad = margin;
        m.limit_joint = j;
      }
      m.max_speed_fraction = std::max(m.max_speed_fraction, std::abs(s.v_rad_s[static_cast<std::size_t>(j)]) / l.v_max_rad_s);
    }
  }
  EXPECT_GE(m.min_limit_margin_rad, 0.0) << "joint " << m.limit_joint + 1 << " left its position limits";
  if (!velocity_overshoot_allowed_) {
    EXPECT_LE(m.max_speed_fraction, 1.0) << "a joint exceeded its rated velocity";
  }

  m.min_clearance_cm = m.min_clearance_moving_cm = std::numeric_limits<double>::infinity();
  std::string contact;
  if (summary.contains("collided_while_moving")) {
    EXPECT_FALSE(summary["collided_while_moving"].get<bool>()) << "the moving arm touched the person\n"
                                                                << logs() << timelineAtLeastClearance();
    if (summary["min_clearance_cm"].is_number()) m.min_clearance_cm = summary["min_clearance_cm"].get<double>();
    if (summary["min_clearance_moving_cm"].is_number()) m.min_clearance_moving_cm = summary["min_clearance_moving_cm"].get<double>();
    EXPECT_GT(summary["human_frames"].get<int>(), 0) << "the observer never saw the person";
    if (summary["collided"].get<bool>()) {
      EXPECT_TRUE(contact_at_rest_allowed_) << "the person touched the arm\n"
                                            << (summary["collided_while_moving"].get<bool>() ? "(logs above)\n" : logs() + timelineAtLeastClearance());
      contact = " (the person walked into the arm at rest)";
    }
  } else {
    ADD_FAILURE() << "no pick-and-place summary";
  }
  EXPECT_GT(m.min_clearance_moving_cm, 0.0);

  // status_t every status_period (20 ms) from the first until the daemon ended or now.
  const double end = daemon_end_s < 0.0 ? DaemonObserver::now() : daemon_end_s;
  const std::vector<double> times = obs_->statusTimes();
  EXPECT_FALSE(times.empty());
  double previous = times.empty() ? end : times.front();
  for (double t : times) {
    if (t > end) break;
    m.max_status_gap_s = std::max(m.max_status_gap_s, t - previous);
    previous = t;
  }
  m.max_status_gap_s = std::max(m.max_status_gap_s, end - previous);
  EXPECT_LT(m.max_status_gap_s, 0.5) << "the daemon stopped reporting status for " << m.max_status_gap_s << " s";

  // How often the contact guard acted (status_t counts since the daemon started).
  char guard[80] = "";
  if (const std::optional<status_t> last = obs_->status())
    std::snprintf(guard, sizeof guard, " | contact brakes %lld, %lld plans into contact kept",
                  static_cast<long long>(last->contact_brakes), static_cast<long long>(last->contact_brakes_worse));

  // How the host treated the row: planning step time and torque-loop deadlines missed.
  char host[120] = "";
  if (summary.is_object() && summary.contains("plan_ms_p99"))
    std::snprintf(host, sizeof host, " | planning p50 %.1f ms p99 %.1f ms, %lld missed cycles", summary.value("plan_ms_p50", 0.0),
                  summary.value("plan_ms_p99", 0.0), static_cast<long long>(summary.value("missed_cycles", 0)));
  std::printf("FAULT ROW %-28s | %s | min clearance %.2f cm, %.2f cm while moving%s | min limit margin %.3f rad (joint %d) | max speed %.0f %% of rated | "
              "longest status gap %.0f ms%s%s\n",
              name_.c_str(), reaction.c_str(), m.min_clearance_cm, m.min_clearance_moving_cm, contact.c_str(), m.min_limit_margin_rad, m.limit_joint + 1,
              100.0 * m.max_speed_fraction, 1e3 * m.max_status_gap_s, guard, host);
  std::fflush(stdout);
  return m;
}

std::string FaultRow::timelineAtLeastClearance() const {
  if (!stack_) return {};
  std::ifstream in(stack_->dir() / "timeline.csv");
  std::string header;
  if (!in || !std::getline(in, header)) return "---- no timeline.csv\n";
  struct Row {
    double t_s;
    double clearance_m;
    std::string line;
  };
  std::vector<Row> rows;
  for (std::string line; std::getline(in, line);) {
    double t = 0.0, c = 0.0;
    if (std::sscanf(line.c_str(), "%lf,%lf", &t, &c) == 2) rows.push_back({t, c, line});  // inf parses too
  }
  const auto least = std::min_element(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.clearance_m < b.clearance_m; });
  if (least == rows.end()) return "---- timeline.csv is empty\n";
  std::string s = "---- timeline.csv around the least clearance (" + std::to_string(least->clearance_m) + " m at " +
                  std::to_string(least->t_s) + " s)\n" + header + "\n";
  double next_s = least->t_s - 1.5;
  for (const Row& r : rows) {
    if (r.t_s > least->t_s + 0.3) break;
    if (r.t_s >= next_s || &r == &*least) {
      s += r.line + (&r == &*least ? "   <- least\n" : "\n");
      next_s = std::max(next_s, r.t_s) + 0.05;
    }
  }
  return s;
}

std::string FaultRow::logs() const {
  std::string s = stack_ ? stack_->logs() : std::string();
  if (pick_place_) s += "---- pick_place.log\n" + pick_place_->log();
  return s;
}

}  // namespace cosmik::test
