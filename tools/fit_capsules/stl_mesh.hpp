#pragma once
// The vertices of an STL mesh (binary or ASCII), in the file's own units.
#include <string>
#include <vector>

#include <Eigen/Core>

namespace cosmik::fit {

/// Every triangle corner of the file (shared corners repeated). Throws std::runtime_error naming
/// the file when it cannot be read or is truncated.
std::vector<Eigen::Vector3d> readStlVertices(const std::string& path);

}  // namespace cosmik::fit
