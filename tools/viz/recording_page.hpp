#pragma once
// A recording as one self-contained HTML file: the bundled page (index.html with viz.css and
// viz.js inlined) and the frames it plays, so it opens from disk in any browser, with nothing
// fetched. The page plays window.COSMIK_RECORDING instead of connecting to a server:
//   {"title": "...", "frames": [frame (view_frame.hpp) with "t_s"], "chart": {"t_s": [...], series...}}
#include <string>

#include <nlohmann/json.hpp>

namespace cosmik::viz {

/// The page from `web_root` with `recording` embedded. Throws std::runtime_error naming a file of
/// the page that is missing (build the cosmik_viz_web target).
[[nodiscard]] std::string recordingPage(const std::string& web_root, const nlohmann::json& recording);

}  // namespace cosmik::viz
