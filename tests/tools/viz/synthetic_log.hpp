#pragma once
// An LCM log of a few seconds of what cosmikd and an estimator publish, written as lcm-logger
// would: the arm swinging joint 1, a plan per 20 ms, status, a person of two capsules at 25 Hz.
// The log player's tests read it back without a daemon.
#include <cstdint>
#include <string>

namespace cosmik::test {

struct SyntheticLog {
  std::int64_t start_us = 1'700'000'000'000'000;  ///< first event. [us]
  double duration_s = 4.0;
};

/// Writes the log to `path`; returns how many events it holds. Throws std::runtime_error when
/// the file cannot be written.
int writeSyntheticLog(const std::string& path, const SyntheticLog& log = {});

}  // namespace cosmik::test
