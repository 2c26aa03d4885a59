#pragma once
// Where the bundled page lives (index.html, viz.js, viz.css): <prefix>/share/cosmik/viz beside
// <prefix>/bin, in the build tree and in an installed package alike.
#include <string>

namespace cosmik::viz {

/// The web root next to the running program's bin directory.
[[nodiscard]] std::string defaultWebRoot();

}  // namespace cosmik::viz
