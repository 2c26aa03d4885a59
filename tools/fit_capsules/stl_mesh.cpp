#include "tools/fit_capsules/stl_mesh.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace cosmik::fit {
namespace {

std::vector<Eigen::Vector3d> asciiVertices(const std::string& text) {
  std::vector<Eigen::Vector3d> out;
  std::istringstream in(text);
  std::string word;
  while (in >> word) {
    if (word != "vertex") continue;
    Eigen::Vector3d v;
    in >> v.x() >> v.y() >> v.z();
    out.push_back(v);
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector3d> readStlVertices(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  const std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // A binary file is 84 + 50 n bytes; an ASCII one starts with "solid" and names facets.
  if (data.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50ull * n) {
      std::vector<Eigen::Vector3d> out;
      out.reserve(3ull * n);
      for (std::uint32_t t = 0; t < n; ++t) {
        const char* tri = data.data() + 84 + 50ull * t + 12;  // after the normal
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, tri + 12 * k, 12);
          out.emplace_back(xyz[0], xyz[1], xyz[2]);
        }
      }
      return out;
    }
  }
  if (data.rfind("solid", 0) == 0) {
    std::vector<Eigen::Vector3d> out = asciiVertices(data);
    if (!out.empty()) return out;
  }
  throw std::runtime_error(path + ": neither a binary STL (84 + 50 n bytes) nor an ASCII one with vertices");
}

}  // namespace cosmik::fit
