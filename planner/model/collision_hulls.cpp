#include "planner/model/collision_hulls.hpp"

#include <stdexcept>

#include "planner/config/yaml_map.hpp"
#include "planner/model/model_error.hpp"

namespace cosmik::model {

std::vector<LinkHull> loadCollisionHulls(const std::string& path, const RobotModel& model) {
  try {
    const config::YamlMap root = config::YamlMap::loadFile(path);
    root.rejectUnknown({"hulls"});
    root.require("hulls");
    std::vector<LinkHull> hulls;
    for (const config::YamlMap& h : root.maps("hulls")) {
      h.rejectUnknown({"link", "points_m"});
      LinkHull hull;
      hull.link = h.text("link");
      const std::optional<int> frame = model.findFrame(hull.link);
      if (!frame) h.fail("link", "link '" + hull.link + "' is not on the robot's chain");
      for (const LinkHull& other : hulls)
        if (other.link == hull.link) h.fail("link", "link '" + hull.link + "' given twice");
      const Frame& f = model.frames[static_cast<std::size_t>(*frame)];
      hull.body = f.body;
      h.require("points_m");
      const std::vector<double> xyz = h.numbers("points_m", {});
      if (xyz.empty() || xyz.size() % 3 != 0)
        h.fail("points_m", "expected x, y, z triples, got " + std::to_string(xyz.size()) + " numbers");
      for (std::size_t i = 0; i < xyz.size(); i += 3)
        hull.points_body.push_back(f.X_body_frame * Eigen::Vector3d(xyz[i], xyz[i + 1], xyz[i + 2]));
      hulls.push_back(std::move(hull));
    }
    return hulls;
  } catch (const std::invalid_argument& e) {
    throw ModelError(e.what());
  }
}

}  // namespace cosmik::model
