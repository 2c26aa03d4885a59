#pragma once
// command_t.sequence must increase by one per command from a source, across cosmik-cli runs:
// the last number is kept in a small state file, updated under an exclusive lock.
#include <cstdint>
#include <string>

namespace cosmik::cli {

/// ${XDG_STATE_HOME:-$HOME/.local/state}/cosmik-cli/command_sequence
[[nodiscard]] std::string defaultSequenceFile();

/// Reads the last sequence from `path` (0 when absent), stores and returns it plus one.
/// Throws std::runtime_error naming the file when it cannot be read or written.
[[nodiscard]] std::int64_t nextCommandSequence(const std::string& path);

}  // namespace cosmik::cli
