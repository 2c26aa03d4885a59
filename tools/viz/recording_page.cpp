#include "tools/viz/recording_page.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cosmik::viz {
namespace {

std::string readPageFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("the page's " + path.string() + " is missing (build the cosmik_viz_web target)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Text placed inside <script> or <style> must not close the element early.
std::string inScript(std::string text) {
  for (std::size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 3) text.replace(at, 2, "<\\/");
  return text;
}

void replaceOnce(std::string& page, const std::string& from, const std::string& to) {
  const auto at = page.find(from);
  if (at == std::string::npos) throw std::runtime_error("the page's index.html has no " + from);
  page.replace(at, from.size(), to);
}

}  // namespace

std::string recordingPage(const std::string& web_root, const nlohmann::json& recording) {
  const std::filesystem::path root(web_root);
  std::string page = readPageFile(root / "index.html");
  const std::string css = readPageFile(root / "viz.css");
  const std::string js = readPageFile(root / "viz.js");
  const std::string data = recording.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  replaceOnce(page, R"(<link rel="stylesheet" href="viz.css">)", "<style>\n" + inScript(css) + "\n</style>");
  replaceOnce(page, R"(<script src="viz.js"></script>)",
              "<script>window.COSMIK_RECORDING = " + inScript(data) + ";</script>\n<script>\n" + inScript(js) + "\n</script>");
  return page;
}

}  // namespace cosmik::viz
