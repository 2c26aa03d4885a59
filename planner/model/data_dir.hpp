#pragma once
// Where the shipped data (robot models, example configs, scenarios) lives, for every binary:
// $COSMIK_DATA_DIR when set (an installed service sets it), else <prefix>/share/cosmik next to an
// installed binary (<prefix>/bin/..), else the source tree the binary was built from.
#include <string>

namespace cosmik::model {

/// The data root (see above). Throws ModelError when $COSMIK_DATA_DIR names no directory.
[[nodiscard]] std::string dataDir();

/// dataDir() + "/" + relative, e.g. dataPath("planner/robots/panda/panda.yaml").
[[nodiscard]] std::string dataPath(const std::string& relative);

}  // namespace cosmik::model
