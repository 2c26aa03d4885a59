// cosmik-fit-capsules: fits one capsule to each group of a robot's collision meshes, checks with
// FCL that every mesh vertex lies inside it, and writes the hull points that cosmik-cli
// check-robot tests the capsules against (planner/model/collision_hulls.hpp).
//
//   cosmik-fit-capsules --robot planner/robots/openarm/openarm.yaml
//     --meshes planner/robots/openarm/collision_meshes.yaml --mesh-root DIR
//     --hulls-out planner/robots/openarm/openarm_hulls.yaml
//
// (one command line) prints the capsules as `capsules:` entries of the robot YAML (link frames, metres).
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fcl/narrowphase/collision.h>

#include "planner/config/yaml_map.hpp"
#include "planner/model/robot_description.hpp"
#include "tools/fit_capsules/capsule_fit.hpp"
#include "tools/fit_capsules/stl_mesh.hpp"

namespace {

using namespace cosmik;
using Eigen::Vector3d;

struct Group {
  std::string link;
  std::vector<Vector3d> points_link;  ///< every mesh vertex of the group, link frame [m]
};

/// Vertices inside the capsule by FCL's capsule-sphere test (an independent implementation):
/// returns how many of `points` FCL finds outside.
int fclOutside(const geometry::Capsule& c, const std::vector<Vector3d>& points) {
  const Vector3d axis = c.p1 - c.p0;
  const double len = axis.norm();
  fcl::Transform3d X = fcl::Transform3d::Identity();
  X.translation() = 0.5 * (c.p0 + c.p1);
  if (len > 0.0) X.linear() = Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), axis / len).toRotationMatrix();
  const auto capsule = std::make_shared<fcl::Capsuled>(c.radius, len);
  const auto point = std::make_shared<fcl::Sphered>(1e-9);
  int outside = 0;
  for (const Vector3d& p : points) {
    fcl::Transform3d Xp = fcl::Transform3d::Identity();
    Xp.translation() = p;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(capsule.get(), X, point.get(), Xp, request, result);
    if (!result.isCollision()) ++outside;
  }
  return outside;
}

std::string xyz(const Vector3d& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.4f, %.4f, %.4f]", p.x() + 0.0, p.y() + 0.0, p.z() + 0.0);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fits capsules to a robot's collision meshes and writes their hull points"};
  std::string robot_yaml, meshes_yaml, mesh_root, hulls_out;
  int directions = 1000;
  app.add_option("--robot", robot_yaml, "robot YAML (its URDF names the links)")->required();
  app.add_option("--meshes", meshes_yaml, "which mesh goes to which capsule and link, and where")->required();
  app.add_option("--mesh-root", mesh_root, "folder the mesh files are relative to")->required();
  app.add_option("--hulls-out", hulls_out, "write the hull points of every link here");
  app.add_option("--hull-directions", directions, "directions sampled for the hull points")->check(CLI::Range(50, 100000));
  CLI11_PARSE(app, argc, argv);
  try {
    const model::RobotDescription robot = model::loadRobotDescription(robot_yaml);
    const config::YamlMap spec = config::YamlMap::loadFile(meshes_yaml);
    spec.rejectUnknown({"meshes"});
    std::vector<std::string> order;  // capsule names in file order
    std::map<std::string, Group> groups;
    std::vector<std::string> link_order;
    std::map<std::string, std::vector<Vector3d>> link_points;
    for (const config::YamlMap& m : spec.maps("meshes")) {
      m.rejectUnknown({"capsule", "link", "file", "xyz", "scale"});
      const std::string name = m.text("capsule");
      const std::string link = m.text("link");
      if (!robot.model.findFrame(link)) m.fail("link", "'" + link + "' is not on the robot's chain");
      if (!groups.count(name)) {
        order.push_back(name);
        groups[name].link = link;
      } else if (groups[name].link != link) {
        m.fail("link", "capsule '" + name + "' is on '" + groups[name].link + "' already");
      }
      if (!link_points.count(link)) link_points[link], link_order.push_back(link);
      const Vector3d origin = m.vec3("xyz");
      const Vector3d scale = m.vec3("scale");
      for (const Vector3d& v : fit::readStlVertices(mesh_root + "/" + m.text("file"))) {
        const Vector3d p = origin + scale.cwiseProduct(v);
        groups[name].points_link.push_back(p);
        link_points[link].push_back(p);
      }
    }
    std::printf("capsules:\n");
    int failures = 0;
    for (const std::string& name : order) {
      const Group& g = groups[name];
      const geometry::Capsule c = fit::fitCapsule(g.points_link);
      const int fcl_out = fclOutside(c, g.points_link);
      failures += fcl_out;
      std::printf("  - {name: %s, link: %s, p0: %s, p1: %s, radius: %.4f}  # %zu vertices, %.3f l, FCL: %d outside\n",
                  name.c_str(), g.link.c_str(), xyz(c.p0).c_str(), xyz(c.p1).c_str(), c.radius, g.points_link.size(),
                  1e3 * fit::capsuleVolume(c), fcl_out);
    }
    if (!hulls_out.empty()) {
      std::ofstream out(hulls_out);
      if (!out) throw std::runtime_error(hulls_out + ": cannot write");
      out << "# Generated by cosmik-fit-capsules from " << meshes_yaml << " (" << directions
          << " directions): the extreme points\n# of each link's collision meshes, link frame, metres, x y z "
             "triples. check-robot tests the capsules against them.\nhulls:\n";
      for (const std::string& link : link_order) {
        const std::vector<Vector3d> hull = fit::supportPoints(link_points[link], directions);
        out << "  - link: " << link << "\n    points_m: [";
        for (std::size_t i = 0; i < hull.size(); ++i) {
          char buf[96];
          std::snprintf(buf, sizeof buf, "%s%.5f, %.5f, %.5f", i == 0 ? "" : (i % 4 == 0 ? ",\n      " : ", "),
                        hull[i].x() + 0.0, hull[i].y() + 0.0, hull[i].z() + 0.0);
          out << buf;
        }
        out << "]\n";
        std::fprintf(stderr, "%s: %zu hull points of %zu vertices\n", link.c_str(), hull.size(), link_points[link].size());
      }
    }
    if (failures > 0) {
      std::fprintf(stderr, "FCL finds %d mesh vertices outside their capsule\n", failures);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cosmik-fit-capsules: %s\n", e.what());
    return 1;
  }
}
