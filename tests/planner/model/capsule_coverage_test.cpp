// The capsule coverage check against FCL: for OpenArm's capsules and the hull points of its
// collision meshes, a point is inside exactly when FCL's capsule-sphere test finds a point-sized
// sphere there touching one of its body's capsules; every link is covered, and shrinking any
// capsule uncovers its link, named.
#include "planner/model/capsule_coverage.hpp"

#include <memory>

#include <fcl/narrowphase/collision.h>
#include <gtest/gtest.h>

#include "planner/model/collision_hulls.hpp"
#include "planner/model/model_error.hpp"
#include "planner/model/robot_description.hpp"

namespace cosmik::model {
namespace {

const std::string kYaml = std::string(COSMIK_SOURCE_DIR) + "/planner/robots/openarm/openarm.yaml";

/// Whether FCL finds `p` within `grow` of a capsule of `body` (body frame).
bool fclInside(const RobotDescription& robot, int body, const Eigen::Vector3d& p, double grow) {
  const auto point = std::make_shared<fcl::Sphered>(1e-9);
  fcl::Transform3d Xp = fcl::Transform3d::Identity();
  Xp.translation() = p;
  for (const LinkCapsule& lc : robot.capsules) {
    if (lc.body != body) continue;
    const geometry::Capsule& c = lc.capsule_body;
    const Eigen::Vector3d axis = c.p1 - c.p0;
    fcl::Transform3d X = fcl::Transform3d::Identity();
    X.translation() = 0.5 * (c.p0 + c.p1);
    std::shared_ptr<fcl::CollisionGeometryd> shape;
    if (axis.norm() > 0.0) {
      X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()).toRotationMatrix();
      shape = std::make_shared<fcl::Capsuled>(c.radius + grow, axis.norm());
    } else {
      shape = std::make_shared<fcl::Sphered>(c.radius + grow);
    }
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(shape.get(), X, point.get(), Xp, request, result);
    if (result.isCollision()) return true;
  }
  return false;
}

TEST(CapsuleCoverageTest, OpenArmCapsulesCoverEveryLinkAndFclAgrees) {
  const RobotDescription robot = loadRobotDescription(kYaml);
  const std::vector<LinkHull> hulls = loadCollisionHulls(robot.collision_hulls_path, robot.model);
  ASSERT_EQ(hulls.size(), 9u);  // link0..link7 and the hand
  const std::vector<LinkCoverage> coverage = capsuleCoverage(robot, hulls, 0.0);
  for (std::size_t h = 0; h < hulls.size(); ++h) {
    std::printf("%-16s %4d hull points, worst %+.2f mm from the surface, capsules %.3f l\n", coverage[h].link.c_str(),
                coverage[h].points, 1e3 * coverage[h].worst_outside_m, 1e3 * coverage[h].capsule_volume_m3);
    EXPECT_EQ(coverage[h].outside, 0) << hulls[h].link;
    EXPECT_GT(coverage[h].points, 20) << hulls[h].link;
    for (const Eigen::Vector3d& p : hulls[h].points_body)
      ASSERT_TRUE(fclInside(robot, hulls[h].body, p, 1e-7)) << hulls[h].link << " point " << p.transpose();
  }
  EXPECT_NO_THROW(requireCoverage(coverage));
}

TEST(CapsuleCoverageTest, AShrunkCapsuleUncoversItsLinkAndFclSeesThePointOutside) {
  const RobotDescription original = loadRobotDescription(kYaml);
  const std::vector<LinkHull> hulls = loadCollisionHulls(original.collision_hulls_path, original.model);
  for (std::size_t k = 0; k < original.capsules.size(); ++k) {
    RobotDescription robot = original;
    robot.capsules[k].capsule_body.radius -= 3e-3;
    const std::vector<LinkCoverage> coverage = capsuleCoverage(robot, hulls, 1e-3);
    bool named = false;
    try {
      requireCoverage(coverage);
    } catch (const ModelError& e) {
      const std::string msg = e.what();
      std::size_t h = 0;
      while (h < hulls.size() && msg.find("link '" + hulls[h].link + "'") == std::string::npos) ++h;
      ASSERT_LT(h, hulls.size()) << msg;
      EXPECT_EQ(hulls[h].body, robot.capsules[k].body) << msg;
      EXPECT_EQ(msg.rfind("capsules: link '", 0), 0u) << msg;
      // The worst point is outside for FCL too, and inside the unshrunk capsule.
      EXPECT_FALSE(fclInside(robot, hulls[h].body, coverage[h].worst_point_body, 0.0)) << msg;
      EXPECT_TRUE(fclInside(original, hulls[h].body, coverage[h].worst_point_body, 1e-7)) << msg;
      named = true;
    }
    EXPECT_TRUE(named) << "shrinking " << robot.capsules[k].name << " by 3 mm left every link covered";
  }
}

TEST(CapsuleCoverageTest, ALinkWithoutCapsulesIsNotCovered) {
  RobotDescription robot = loadRobotDescription(kYaml);
  const std::vector<LinkHull> hulls = loadCollisionHulls(robot.collision_hulls_path, robot.model);
  const int body = robot.capsules.back().body;
  std::erase_if(robot.capsules, [&](const LinkCapsule& c) { return c.body == body; });
  try {
    requireCoverage(capsuleCoverage(robot, hulls, 1e-3));
    ADD_FAILURE() << "no error";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("no capsule on its body"), std::string::npos) << e.what();
  }
}

TEST(CapsuleCoverageTest, HullFileErrorsNameTheKey) {
  const RobotDescription robot = loadRobotDescription(kYaml);
  const std::string path = ::testing::TempDir() + "/hulls.yaml";
  const auto errorOf = [&](const std::string& text) {
    FILE* f = std::fopen(path.c_str(), "w");
    std::fputs(text.c_str(), f);
    std::fclose(f);
    try {
      (void)loadCollisionHulls(path, robot.model);
    } catch (const ModelError& e) {
      return std::string(e.what());
    }
    return std::string("<no error>");
  };
  EXPECT_NE(errorOf("hulls:\n  - {link: openarm_link9, points_m: [0, 0, 0]}\n").find("hulls[0].link: link 'openarm_link9' is not on"),
            std::string::npos);
  EXPECT_NE(errorOf("hulls:\n  - {link: openarm_link1, points_m: [0, 0]}\n").find("hulls[0].points_m: expected x, y, z triples"),
            std::string::npos);
  EXPECT_NE(errorOf("hulls:\n  - {link: openarm_link1, points_m: [0, 0, 0]}\n  - {link: openarm_link1, points_m: [0, 0, 0]}\n")
                .find("hulls[1].link: link 'openarm_link1' given twice"),
            std::string::npos);
}

}  // namespace
}  // namespace cosmik::model
