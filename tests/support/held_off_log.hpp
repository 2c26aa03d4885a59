#pragma once
// cosmik-simarm's --held-off-log: when the simulated motors were held off the CPU, one
// "FROM_NS LENGTH_US" line each (start on CLOCK_MONOTONIC, the tests' steady clock).
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace cosmik::test {

struct HeldOff {
  std::int64_t from_ns = 0;    ///< CLOCK_MONOTONIC. [ns]
  std::int64_t length_us = 0;  ///< [us]
};

/// The log's entries; none when the file is missing (cosmik-simarm did not exit cleanly).
inline std::vector<HeldOff> readHeldOffLog(const std::string& path) {
  std::vector<HeldOff> out;
  std::ifstream in(path);
  HeldOff h;
  while (in >> h.from_ns >> h.length_us) out.push_back(h);
  return out;
}

/// Whether the process was held off the CPU at some time in [from_ns, to_ns] (CLOCK_MONOTONIC).
inline bool heldOffDuring(const std::vector<HeldOff>& log, std::int64_t from_ns, std::int64_t to_ns) {
  for (const HeldOff& h : log)
    if (h.from_ns <= to_ns && h.from_ns + h.length_us * 1000 >= from_ns) return true;
  return false;
}

}  // namespace cosmik::test
