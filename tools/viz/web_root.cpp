#include "tools/viz/web_root.hpp"

#include <filesystem>
#include <system_error>

namespace cosmik::viz {

std::string defaultWebRoot() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/usr/share/cosmik/viz") : (exe.parent_path().parent_path() / "share/cosmik/viz").string();
}

}  // namespace cosmik::viz
