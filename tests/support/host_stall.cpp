#include "tests/support/host_stall.hpp"

#include <cstdlib>
#include <string_view>

namespace cosmik::test {

bool strictTiming() {
  const char* env = std::getenv("COSMIK_STRICT_TIMING");
  return env != nullptr && std::string_view(env) == "1";
}

Attempts repeatWhileAHostStallSpoils(int attempts, const std::function<bool(int attempt)>& attempt) {
  for (int n = 1;; ++n) {
    const bool spoilt = attempt(n);
    if (!spoilt || n >= attempts) return {n, spoilt};
  }
}

}  // namespace cosmik::test
