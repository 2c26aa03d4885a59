#pragma once
// Typed, path-aware reading of one YAML map for the daemon's config: every error names the full
// key ("cosmikd.yaml: torque_loop.priority: expected a whole number, got 'high'"), and keys the
// reader does not know are rejected so that a typo cannot leave a setting at its default.
#include <initializer_list>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace cosmik::daemon {

class YamlMap {
 public:
  /// `path` is the key of `node` itself ("cosmikd.yaml: planner"). A missing or null node is an
  /// empty map; anything else that is not a map is an error.
  YamlMap(const YAML::Node& node, std::string path);

  [[nodiscard]] bool has(const char* key) const;
  /// Full name of `key`, for messages.
  [[nodiscard]] std::string keyPath(const char* key) const;
  [[noreturn]] void fail(const char* key, const std::string& why) const;

  /// The value of `key`, or `fallback` when absent. Wrong types are errors.
  [[nodiscard]] double number(const char* key, double fallback) const;
  [[nodiscard]] int integer(const char* key, int fallback) const;
  [[nodiscard]] bool boolean(const char* key, bool fallback) const;
  [[nodiscard]] std::string text(const char* key, const std::string& fallback) const;
  [[nodiscard]] std::vector<double> numbers(const char* key, const std::vector<double>& fallback) const;
  [[nodiscard]] std::vector<int> integers(const char* key, const std::vector<int>& fallback) const;
  /// Like number() but the value must be > 0 (or >= 0 with allow_zero).
  [[nodiscard]] double positive(const char* key, double fallback, bool allow_zero = false) const;
  /// A string that must be one of `choices`.
  [[nodiscard]] std::string choice(const char* key, const std::string& fallback,
                                   std::initializer_list<const char*> choices) const;

  /// A required key: fails with "<key>: required" when absent.
  [[nodiscard]] YAML::Node require(const char* key) const;
  /// The sub-map under `key` (empty when absent).
  [[nodiscard]] YamlMap map(const char* key) const;
  /// The raw node under `key` (undefined when absent).
  [[nodiscard]] YAML::Node node(const char* key) const;

  /// Fails on the first key not in `known`, and on a key given twice.
  void rejectUnknown(std::initializer_list<const char*> known) const;

  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string path_;
};

}  // namespace cosmik::daemon
