// Which capsule pairs the planner's self-collision check needs: the shipped Panda's
// self_collision_pairs against a dense sampling of the joint space inside the URDF limits.
//
// Sampling is not a proof. A listed pair that comes within the margin does so at a sampled
// configuration, a witness. "Never within the margin" holds only up to the sampling gap: between
// samples a pair's clearance can dip by at most sum_k |dq_k| R_k, R_k a bound on how far the
// pair's capsule ends are from joint k's axis. The table prints L*h = sum_k R_k times the mean
// sample spacing h in the joints that move the pair, and the minimum after a local descent from
// the best sample ("refined"); a pair's slack is the larger of L*h and kSlackFloor. Every
// unlisted pair depends on at most three joints, where the samples are dense: L*h <= 2.6 cm at
// 10^6 samples (4.1 cm at the ASan count), and the nearest unlisted pair that counts as apart,
// link4-hand_b, has 9.5 cm.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "planner/geometry/capsule_capsule.hpp"
#include "planner/model/kinematics.hpp"
#include "planner/model/robot_description.hpp"
#include "planner/mppi/mppi_config.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define COSMIK_SELF_PAIRS_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define COSMIK_SELF_PAIRS_ASAN 1
#endif
#endif

namespace cosmik::model {
namespace {

#ifdef COSMIK_SELF_PAIRS_ASAN
constexpr int kRandomSamples = 250'000;  // ASan -O1 runs this ~20x slower
#else
constexpr int kRandomSamples = 1'000'000;
#endif
constexpr int kFullEvery = 8;  // every pair is evaluated on every 8th sample (see accumulate)
// Grid of UnlistedExceptionsCloseOnlyAtTheirJointLimits [rad]: along a pair's first joint
// (R_k <= 0.3 m) and its others (R_k <= 0.1 m); any configuration is within 4 mm of clearance of
// its nearest grid point.
#ifdef COSMIK_SELF_PAIRS_ASAN
constexpr double kProfileStep = 0.01, kProfileOtherStep = 0.04;
#else
constexpr double kProfileStep = 0.005, kProfileOtherStep = 0.02;
#endif
constexpr double kSnapProbability = 1.0 / 8.0;  // per joint and sample: at a limit, not uniform
// Least slack: above the largest drop of any pair's minimum in the local descent (0.3 cm at 10^6
// samples, 0.7 cm at the ASan count).
constexpr double kSlackFloor = 0.01;  // [m]

const mppi::MppiConfig kPlannerDefaults{};
constexpr double kInf = std::numeric_limits<double>::infinity();

enum class PairClass { kRigid, kAdjacent, kListed, kUnlisted };

const char* className(PairClass c) {
  switch (c) {
    case PairClass::kRigid: return "rigid";
    case PairClass::kAdjacent: return "adjacent";
    case PairClass::kListed: return "listed";
    case PairClass::kUnlisted: return "unlisted";
  }
  return "?";
}

/// Unlisted pairs that come within the margin, and why they may stay unchecked.
enum class Exception {
  kNone,
  kWristFold,   // panda.yaml's wrist fold: in contact only near joint 6's lower limit
  kAlwaysNear,  // never farther apart than the margin: a check would flag every state
  kNoContact,   // within the margin, but the joint ranges keep the capsules out of contact
};

struct ExceptionEntry {
  const char* a;
  const char* b;
  Exception why;
  bool in_yaml_comment;
};

constexpr ExceptionEntry kExceptions[] = {
    // "the wrist fold link5-hand, which Franka's capsules already close at q = 0".
    {"link5a", "hand_a", Exception::kWristFold, true},
    {"link5a", "hand_b", Exception::kWristFold, true},
    {"link5b", "hand_a", Exception::kWristFold, true},
    {"link5b", "hand_b", Exception::kWristFold, true},
    // Not explained by panda.yaml's comment.
    {"link1", "link3", Exception::kAlwaysNear, false},  // shoulder column vs upper arm at joint 2
    {"link3", "link5a", Exception::kNoContact, false},  // upper arm vs forearm at the elbow
    {"link3", "link5b", Exception::kNoContact, false},
    {"link5a", "link7a", Exception::kNoContact, false},  // forearm vs link7 at the wrist
    {"link5a", "link7b", Exception::kNoContact, false},
    {"link5b", "link7a", Exception::kNoContact, false},
    {"link5b", "link7b", Exception::kNoContact, false},
};
constexpr double kWristFoldReach = 0.25;  // [rad] "near joint 6's lower limit"

struct PairStats {
  int a = 0, b = 0;  // capsule indices, a < b
  PairClass cls = PairClass::kRigid;
  Exception exception = Exception::kNone;
  bool in_yaml_comment = false;
  int body_lo = 0, body_hi = 0;
  double min_m = kInf;          // over all samples
  double max_m = -kInf;
  double min_planner_m = kInf;  // over samples whose joints are inside the planner's limits
  Eigen::VectorXd q_at_min;
  double refined_m = 0.0;        // local descent from q_at_min
  double lipschitz_m_rad = 0.0;  // sum_k R_k over `joints`
  double spacing_rad = 0.0;      // mean sample spacing in `joints`
  std::vector<int> joints;       // joints k that move the pair (joint k moves body k + 1)
  unsigned joint_mask = 0;
  [[nodiscard]] double slack() const { return std::max(kSlackFloor, lipschitz_m_rad * spacing_rad); }
};

class SelfPairs {
 public:
  explicit SelfPairs(RobotDescription desc) : desc_(std::move(desc)) {
    const int n = static_cast<int>(desc_.capsules.size());
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        PairStats p;
        p.a = a;
        p.b = b;
        p.body_lo = std::min(body(a), body(b));
        p.body_hi = std::max(body(a), body(b));
        if (p.body_lo == p.body_hi) {
          p.cls = PairClass::kRigid;
        } else if (p.body_hi - p.body_lo == 1) {
          p.cls = PairClass::kAdjacent;
        } else {
          const bool listed = std::find(desc_.self_pairs.begin(), desc_.self_pairs.end(),
                                        std::pair<int, int>{a, b}) != desc_.self_pairs.end();
          p.cls = listed ? PairClass::kListed : PairClass::kUnlisted;
        }
        for (const ExceptionEntry& e : kExceptions)
          if ((name(a) == e.a && name(b) == e.b) || (name(a) == e.b && name(b) == e.a)) {
            p.exception = e.why;
            p.in_yaml_comment = e.in_yaml_comment;
          }
        lipschitz(p);
        pairs_.push_back(p);
      }
  }

  const RobotDescription& desc() const { return desc_; }
  const std::vector<PairStats>& pairs() const { return pairs_; }
  int body(int capsule) const { return desc_.capsules[static_cast<std::size_t>(capsule)].body; }
  const std::string& name(int capsule) const { return desc_.capsules[static_cast<std::size_t>(capsule)].name; }
  std::string pairName(const PairStats& p) const { return name(p.a) + "-" + name(p.b); }
  int samples() const { return samples_; }

  /// Every corner of the joint box, then kRandomSamples draws (uniform, each joint at one of
  /// its limits with kSnapProbability); then a local descent per pair from its best sample.
  void sample(unsigned seed) {
    const RobotModel& m = desc_.model;
    const int dof = m.dof();
    Eigen::VectorXd q(dof);
    for (PairStats& p : pairs_) p.q_at_min = Eigen::VectorXd::Zero(dof);
    for (unsigned c = 0; c < (1u << dof); ++c) {
      for (int j = 0; j < dof; ++j) q[j] = (c >> j & 1u) ? m.joints[j].limits.q_max_rad : m.joints[j].limits.q_min_rad;
      accumulate(q);
    }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int s = 0; s < kRandomSamples; ++s) {
      for (int j = 0; j < dof; ++j) {
        const JointLimits& l = m.joints[j].limits;
        const double u = unit(rng);
        if (u < kSnapProbability / 2) q[j] = l.q_min_rad;
        else if (u < kSnapProbability) q[j] = l.q_max_rad;
        else q[j] = l.q_min_rad + unit(rng) * (l.q_max_rad - l.q_min_rad);
      }
      accumulate(q);
    }
    for (PairStats& p : pairs_) {
      double volume = 1.0;
      for (const int k : p.joints) volume *= m.joints[k].limits.q_max_rad - m.joints[k].limits.q_min_rad;
      const double uniform = samples_ * std::pow(1.0 - kSnapProbability, static_cast<double>(p.joints.size()));
      p.spacing_rad = p.joints.empty() ? 0.0 : std::pow(volume / uniform, 1.0 / static_cast<double>(p.joints.size()));
      refine(p);
    }
  }

  /// Clearance of one pair at q. [m]
  double clearance(const PairStats& p, const Eigen::VectorXd& q) {
    pose(q);
    return clearanceAtPose(p);
  }
  void pose(const Eigen::VectorXd& q) { forwardKinematics(desc_.model, q, X_); }
  double clearanceAtPose(const PairStats& p) const {
    return geometry::capsuleCapsule(world(p.a), world(p.b)).clearance();
  }

 private:
  geometry::Capsule world(int capsule) const {
    const LinkCapsule& c = desc_.capsules[static_cast<std::size_t>(capsule)];
    const Eigen::Isometry3d& X = X_[static_cast<std::size_t>(c.body)];
    return {X * c.capsule_body.p0, X * c.capsule_body.p1, c.capsule_body.radius};
  }

  void accumulate(const Eigen::VectorXd& q) {
    const RobotModel& m = desc_.model;
    const double lim = kPlannerDefaults.joint_limit_margin_rad;
    unsigned inside = 0;  // joints inside the planner's limits
    for (int j = 0; j < m.dof(); ++j)
      if (q[j] >= m.joints[j].limits.q_min_rad + lim && q[j] <= m.joints[j].limits.q_max_rad - lim) inside |= 1u << j;
    forwardKinematics(m, q, X_);
    // Every kFullEvery-th sample evaluates every pair; the others only the pairs on bodies two or
    // more apart (rigid and adjacent pairs move with one joint at most) whose lower bound could
    // lower their minimum. The maximum is over the evaluated samples.
    const bool full = samples_ % kFullEvery == 0;
    const std::size_t n = desc_.capsules.size();
    world_.resize(n);
    centre_.resize(n);
    half_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      world_[i] = world(static_cast<int>(i));
      centre_[i] = 0.5 * (world_[i].p0 + world_[i].p1);
      half_[i] = 0.5 * (world_[i].p1 - world_[i].p0).norm();
    }
    for (PairStats& p : pairs_) {
      const auto a = static_cast<std::size_t>(p.a), b = static_cast<std::size_t>(p.b);
      // Lower bound: the shorter segment lies within its half length of its midpoint.
      const std::size_t s = half_[a] <= half_[b] ? a : b, l = s == a ? b : a;
      const geometry::Capsule& L = world_[l];
      const Eigen::Vector3d e = L.p1 - L.p0;
      const double t = std::clamp((centre_[s] - L.p0).dot(e) / e.squaredNorm(), 0.0, 1.0);
      const double lower = (centre_[s] - L.p0 - t * e).norm() - half_[s] - world_[a].radius - world_[b].radius;
      const bool in_planner = (inside & p.joint_mask) == p.joint_mask;
      if (!full && (p.cls == PairClass::kRigid || p.cls == PairClass::kAdjacent ||
                    (lower >= p.min_m && (!in_planner || lower >= p.min_planner_m))))
        continue;
      const double d = geometry::capsuleCapsule(world_[a], world_[b]).clearance();
      if (d < p.min_m) {
        p.min_m = d;
        p.q_at_min = q;
      }
      p.max_m = std::max(p.max_m, d);
      if (in_planner) p.min_planner_m = std::min(p.min_planner_m, d);
    }
    ++samples_;
  }

  /// R_k for every joint between the pair's bodies: a bound on the distance from joint k's axis
  /// of one side's capsule ends (the smaller side; exact for the joint next to that side).
  void lipschitz(PairStats& p) const {
    const RobotModel& m = desc_.model;
    const bool a_low = body(p.a) == p.body_lo;
    const LinkCapsule& lo = desc_.capsules[static_cast<std::size_t>(a_low ? p.a : p.b)];
    const LinkCapsule& hi = desc_.capsules[static_cast<std::size_t>(a_low ? p.b : p.a)];
    auto offset = [&](int j) { return m.joints[j].X_parent_child0.translation().norm(); };
    auto axisDistance = [](const Eigen::Vector3d& x, const Eigen::Vector3d& o, const Eigen::Vector3d& axis) {
      const Eigen::Vector3d r = x - o;
      return (r - r.dot(axis) * axis).norm();
    };
    for (int k = p.body_lo; k < p.body_hi; ++k) {
      // Joint k's axis passes through the origin of body k + 1.
      double r_hi = 0.0, r_lo = 0.0;
      for (const Eigen::Vector3d& x : {hi.capsule_body.p0, hi.capsule_body.p1}) {
        double r = x.norm();
        if (k + 1 == p.body_hi) r = axisDistance(x, Eigen::Vector3d::Zero(), m.joints[k].axis_child);
        else for (int j = k + 1; j < p.body_hi; ++j) r += offset(j);
        r_hi = std::max(r_hi, r);
      }
      for (const Eigen::Vector3d& x : {lo.capsule_body.p0, lo.capsule_body.p1}) {
        double r = x.norm();
        const Eigen::Isometry3d& X0 = m.joints[k].X_parent_child0;
        if (k == p.body_lo) r = axisDistance(x, X0.translation(), X0.linear() * m.joints[k].axis_child);
        else for (int j = p.body_lo; j <= k; ++j) r += offset(j);
        r_lo = std::max(r_lo, r);
      }
      const double r = std::min(r_hi, r_lo);
      if (r > 1e-9) {
        p.joints.push_back(k);
        p.joint_mask |= 1u << k;
        p.lipschitz_m_rad += r;
      }
    }
  }

  /// Compass search over the pair's joints, inside the URDF limits, from the best sample.
  void refine(PairStats& p) {
    const RobotModel& m = desc_.model;
    Eigen::VectorXd q = p.q_at_min, t;
    double best = clearance(p, q);
    for (double step = 0.05; step > 1e-4;) {
      bool improved = false;
      for (const int k : p.joints)
        for (const double sign : {-1.0, 1.0}) {
          t = q;
          t[k] = std::clamp(q[k] + sign * step, m.joints[k].limits.q_min_rad, m.joints[k].limits.q_max_rad);
          const double d = clearance(p, t);
          if (d < best) {
            best = d;
            q = t;
            improved = true;
          }
        }
      if (!improved) step /= 2;
    }
    p.refined_m = best;
  }

  RobotDescription desc_;
  std::vector<PairStats> pairs_;
  std::vector<Eigen::Isometry3d> X_;
  std::vector<geometry::Capsule> world_;
  std::vector<Eigen::Vector3d> centre_;
  std::vector<double> half_;
  int samples_ = 0;
};

std::string configString(const PairStats& p) {
  std::string s = "[";
  char buf[16];
  for (int j = 0; j < p.q_at_min.size(); ++j) {
    if (p.joint_mask >> j & 1u) std::snprintf(buf, sizeof(buf), "%6.2f", p.q_at_min[j]);
    else std::snprintf(buf, sizeof(buf), "%6s", ".");
    s += buf;
  }
  return s + " ]";
}

std::string verdict(const PairStats& p, double margin) {
  switch (p.cls) {
    case PairClass::kRigid: return "";
    case PairClass::kAdjacent: return p.max_m - p.min_m < 1e-9 ? "constant" : (p.min_m > 0 ? "no contact" : "CONTACT");
    case PairClass::kListed: return p.min_m < margin + kSlackFloor ? "used" : "DEAD WEIGHT";
    case PairClass::kUnlisted: break;
  }
  if (p.min_m > margin + p.slack()) return "apart";
  const char* doc = p.in_yaml_comment ? "" : ", not in yaml comment";
  switch (p.exception) {
    case Exception::kWristFold: return std::string("wrist fold") + doc;
    case Exception::kAlwaysNear: return std::string("always near") + doc;
    case Exception::kNoContact: return std::string("no contact") + doc;
    case Exception::kNone: break;
  }
  return "WITHIN MARGIN";
}

TEST(SelfPairsTest, ListedPairsMeetUnlistedOnesStayApartOrAreExceptions) {
  SelfPairs analysis(loadRobotDescription(defaultRobotYaml()));
  ASSERT_EQ(analysis.pairs().size(), 55u);
  const auto t0 = std::chrono::steady_clock::now();
  analysis.sample(20240611u);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double margin = kPlannerDefaults.safety_margin_m;

  std::printf("%d configurations (%d corners + %d random, %.0f %% of joints at a limit) in %.2f s\n",
              analysis.samples(), analysis.samples() - kRandomSamples, kRandomSamples, 100 * kSnapProbability,
              seconds);
  std::printf("safety margin %.1f cm; slack per pair max(%.1f cm, L*h); planner: URDF limits -+ %.2f rad; "
              "max: over every %dth sample\n",
              100 * margin, 100 * kSlackFloor, kPlannerDefaults.joint_limit_margin_rad, kFullEvery);
  std::printf("%-14s %-8s %7s %7s %7s %7s %5s  %-44s %s\n", "pair", "class", "min", "refined", "planner",
              "max", "L*h", "q at min [rad] (.: joint does not move pair)", "verdict");
  std::printf("%-14s %-8s %7s %7s %7s %7s %5s\n", "", "", "[cm]", "[cm]", "[cm]", "[cm]", "[cm]");
  double worst_descent = 0.0, worst_unlisted_lh = 0.0;
  for (const PairStats& p : analysis.pairs()) {
    std::printf("%-14s %-8s %7.1f %7.1f %7.1f %7.1f %5.1f  %-44s %s\n", analysis.pairName(p).c_str(),
                className(p.cls), 100 * p.min_m, 100 * p.refined_m, 100 * p.min_planner_m, 100 * p.max_m,
                100 * p.lipschitz_m_rad * p.spacing_rad, configString(p).c_str(), verdict(p, margin).c_str());
    worst_descent = std::max(worst_descent, p.min_m - p.refined_m);
    if (p.cls == PairClass::kUnlisted)
      worst_unlisted_lh = std::max(worst_unlisted_lh, p.lipschitz_m_rad * p.spacing_rad);
  }
  std::printf("largest drop in the local descent: %.2f cm; largest L*h of an unlisted pair: %.1f cm\n",
              100 * worst_descent, 100 * worst_unlisted_lh);
  EXPECT_LT(worst_descent, kSlackFloor);

  for (const PairStats& p : analysis.pairs()) {
    const std::string name = analysis.pairName(p);
    switch (p.cls) {
      case PairClass::kRigid:
        break;
      case PairClass::kAdjacent:
        // Not checked: either rigid about the joint axis or never in contact.
        EXPECT_TRUE(p.max_m - p.min_m < 1e-9 || p.min_m > 0.0) << name;
        break;
      case PairClass::kListed:
        if (!(p.min_m < margin + kSlackFloor))
          std::printf("*** DEAD WEIGHT: listed pair %s never comes within %.1f cm (min %.1f cm)\n", name.c_str(),
                      100 * (margin + kSlackFloor), 100 * p.min_m);
        EXPECT_LT(p.min_m, margin + kSlackFloor) << name << " is listed but never near";
        break;
      case PairClass::kUnlisted:
        if (p.min_m > margin + p.slack()) break;
        if (!p.in_yaml_comment)
          std::printf("*** unlisted pair %s comes within %.1f cm + slack %.1f cm (min %.1f cm at %s), "
                      "panda.yaml does not say why\n",
                      name.c_str(), 100 * margin, 100 * p.slack(), 100 * p.min_m, configString(p).c_str());
        switch (p.exception) {
          case Exception::kNone:
            ADD_FAILURE() << name << " is unlisted and comes within the margin: min " << p.min_m << " m";
            break;
          case Exception::kAlwaysNear:
            EXPECT_LT(p.max_m, margin) << name;
            break;
          case Exception::kNoContact:
            EXPECT_GT(p.refined_m, 0.0) << name;
            break;
          case Exception::kWristFold:  // see UnlistedExceptionsCloseOnlyAtTheirJointLimits
            EXPECT_EQ(p.joints, (std::vector<int>{5, 6})) << name;
            break;
        }
        break;
    }
  }
}

/// Intervals of grid values where `below` holds, as "[a, b] [c, d]" (empty: "none").
std::string intervals(const std::vector<double>& x, const std::vector<bool>& below) {
  std::string s;
  char buf[48];
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!below[i] || (i > 0 && below[i - 1])) continue;
    std::size_t j = i;
    while (j + 1 < x.size() && below[j + 1]) ++j;
    std::snprintf(buf, sizeof(buf), "%s[%.3f, %.3f]", s.empty() ? "" : " ", x[i], x[j]);
    s += buf;
  }
  return s.empty() ? "none" : s;
}

/// Clearance of a pair as a function of its first joint: minimum over a grid of its other
/// joints (at most two; the rest at 0).
struct Profile {
  int joint = 0;
  std::vector<double> q;          // values of `joint`, limits included
  std::vector<double> clearance;  // [m]
};

/// Profiles of pairs moved by the same joints, from one forward kinematics per grid point.
std::vector<Profile> profiles(SelfPairs& analysis, const std::vector<const PairStats*>& group) {
  const RobotModel& m = analysis.desc().model;
  const std::vector<int>& joints = group.front()->joints;
  auto grid = [&](int k, double h) {
    const JointLimits& l = m.joints[k].limits;
    const int n = static_cast<int>(std::ceil((l.q_max_rad - l.q_min_rad) / h));
    std::vector<double> v;
    for (int i = 0; i <= n; ++i) v.push_back(l.q_min_rad + (l.q_max_rad - l.q_min_rad) * i / n);
    return v;
  };
  std::vector<std::vector<double>> others;
  for (std::size_t i = 1; i < joints.size(); ++i) others.push_back(grid(joints[i], kProfileOtherStep));
  std::vector<Profile> out(group.size());
  for (Profile& pr : out) {
    pr.joint = joints.front();
    pr.q = grid(pr.joint, kProfileStep);
    pr.clearance.assign(pr.q.size(), kInf);
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.dof());
  for (std::size_t x = 0; x < out.front().q.size(); ++x) {
    q[joints.front()] = out.front().q[x];
    std::vector<std::size_t> idx(others.size(), 0);
    while (true) {
      for (std::size_t i = 0; i < others.size(); ++i) q[joints[i + 1]] = others[i][idx[i]];
      analysis.pose(q);
      for (std::size_t g = 0; g < group.size(); ++g)
        out[g].clearance[x] = std::min(out[g].clearance[x], analysis.clearanceAtPose(*group[g]));
      std::size_t i = 0;
      while (i < idx.size() && ++idx[i] == others[i].size()) idx[i++] = 0;
      if (i == idx.size()) break;
    }
  }
  return out;
}

// The unlisted pairs that come within the margin, on a grid of the joints that move them: where
// they are in contact and within the margin, against the URDF and the planner's limits.
TEST(SelfPairsTest, UnlistedExceptionsCloseOnlyAtTheirJointLimits) {
  SelfPairs analysis(loadRobotDescription(defaultRobotYaml()));
  const RobotModel& m = analysis.desc().model;
  const double margin = kPlannerDefaults.safety_margin_m;
  const double lim = kPlannerDefaults.joint_limit_margin_rad;
  std::vector<std::vector<const PairStats*>> groups;  // exceptions moved by the same joints
  for (const PairStats& p : analysis.pairs()) {
    if (p.exception == Exception::kNone) continue;
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& v) { return v.front()->joints == p.joints; });
    if (g == groups.end()) groups.push_back({&p});
    else g->push_back(&p);
  }
  int checked = 0, wrist_closed_at_zero = 0;
  for (const auto& group : groups) {
    const std::vector<Profile> prs = profiles(analysis, group);
    for (std::size_t g = 0; g < group.size(); ++g) {
      const PairStats& p = *group[g];
      const Profile& pr = prs[g];
      const std::string name = analysis.pairName(p);
      const JointLimits& l = m.joints[pr.joint].limits;
      std::vector<bool> contact, near;
      double contact_to = -kInf, min_planner = kInf;
      for (std::size_t i = 0; i < pr.q.size(); ++i) {
        contact.push_back(pr.clearance[i] < 0.0);
        near.push_back(pr.clearance[i] < margin);
        if (contact.back()) contact_to = pr.q[i];
        if (pr.q[i] >= l.q_min_rad + lim && pr.q[i] <= l.q_max_rad - lim)
          min_planner = std::min(min_planner, pr.clearance[i]);
      }
      const double at_zero = analysis.clearance(p, Eigen::VectorXd::Zero(m.dof()));
      std::printf("%-14s q = 0: %5.1f cm; q%d URDF [%.3f, %.3f], planner [%.3f, %.3f]: contact %s; within %.0f cm %s\n",
                  name.c_str(), 100 * at_zero, pr.joint + 1, l.q_min_rad, l.q_max_rad, l.q_min_rad + lim,
                  l.q_max_rad - lim, intervals(pr.q, contact).c_str(), 100 * margin, intervals(pr.q, near).c_str());
      if (min_planner < 0.0)
        std::printf("*** %s overlaps by %.1f cm inside the planner's joint limits (joint_limit_margin_rad %.2f "
                    "does not keep it apart)\n", name.c_str(), -100 * min_planner, lim);
      ++checked;
      switch (p.exception) {
        case Exception::kWristFold:
          EXPECT_EQ(pr.joint, 5) << name;
          EXPECT_LT(contact_to, l.q_min_rad + kWristFoldReach) << name << ": contact away from q6's lower limit";
          if (at_zero < 0.0) ++wrist_closed_at_zero;
          break;
        case Exception::kAlwaysNear:
          EXPECT_LT(*std::max_element(pr.clearance.begin(), pr.clearance.end()), margin) << name;
          break;
        case Exception::kNoContact:
          EXPECT_GT(*std::min_element(pr.clearance.begin(), pr.clearance.end()), 0.0) << name;
          break;
        case Exception::kNone:
          break;
      }
    }
  }
  EXPECT_EQ(checked, static_cast<int>(std::size(kExceptions)));
  EXPECT_GT(wrist_closed_at_zero, 0) << "panda.yaml: the wrist fold is closed at q = 0";
}

}  // namespace
}  // namespace cosmik::model
