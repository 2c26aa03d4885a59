#pragma once
// Typed, path-aware reading of one YAML map, the reader of every config file: each error names
// the file and the full key ("cosmikd.yaml: torque_loop.priority: expected a whole number, got
// 'high'"), a key given twice is refused (YAML would keep one of them without a word), and keys a
// reader does not know are rejected so that a typo cannot leave a setting at its default.
// yaml-cpp stays behind this interface.
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace cosmik::config {

class YamlMap {
 public:
  /// Reads the YAML file at `path`; its keys are shown as "<path>: key". An empty file is an
  /// empty map. Throws std::invalid_argument when the file cannot be read or is not a YAML map.
  [[nodiscard]] static YamlMap loadFile(const std::string& path);
  /// Reads YAML text whose keys are shown as "<name>: key".
  [[nodiscard]] static YamlMap parse(const std::string& text, const std::string& name);
  /// A one-entry map from a command-line override "KEY=VALUE": VALUE is YAML ("0.5", "[1, 2]"),
  /// a dotted KEY names nested maps ("weights.collision=5" is {weights: {collision: 5}}).
  /// Keys are shown as "<name>: key".
  [[nodiscard]] static YamlMap parseOverride(const std::string& key_equals_value, const std::string& name);

  /// An empty map shown as `path`.
  explicit YamlMap(std::string path);

  /// Whether `key` is given (a null value counts as absent).
  [[nodiscard]] bool has(const char* key) const;
  /// The keys in file order.
  [[nodiscard]] std::vector<std::string> keys() const;
  /// Full name of `key`, for messages.
  [[nodiscard]] std::string keyPath(const char* key) const;
  /// Full name of this map ("cosmikd.yaml: planner").
  [[nodiscard]] const std::string& path() const { return path_; }
  /// Throws std::invalid_argument("<path>.<key>: <why>").
  [[noreturn]] void fail(const char* key, const std::string& why) const;
  /// Throws std::invalid_argument("<path>: <why>"), about the map as a whole.
  [[noreturn]] void fail(const std::string& why) const;

  /// Fails with "<key>: required" when `key` is absent.
  void require(const char* key) const;
  /// Fails on the first key not in `known`.
  void rejectUnknown(std::initializer_list<const char*> known) const;
  void rejectUnknown(const std::vector<std::string>& known) const;

  // The value of `key`, or `fallback` when absent; without a fallback the key is required.
  // Wrong types are errors naming what was expected and what was given.
  [[nodiscard]] double number(const char* key, double fallback) const;
  [[nodiscard]] double number(const char* key) const;
  [[nodiscard]] int integer(const char* key, int fallback) const;
  [[nodiscard]] std::int64_t integer64(const char* key, std::int64_t fallback) const;
  [[nodiscard]] std::uint64_t unsigned64(const char* key, std::uint64_t fallback) const;
  [[nodiscard]] bool boolean(const char* key, bool fallback) const;
  [[nodiscard]] std::string text(const char* key, const std::string& fallback) const;
  /// A required string that must not be empty.
  [[nodiscard]] std::string text(const char* key) const;
  /// Like number() but the value must be finite and > 0 (>= 0 with allow_zero).
  [[nodiscard]] double positive(const char* key, double fallback, bool allow_zero = false) const;
  [[nodiscard]] double positive(const char* key) const;
  /// A string that must be one of `choices`.
  [[nodiscard]] std::string choice(const char* key, const std::string& fallback,
                                   std::initializer_list<const char*> choices) const;

  // Lists: `fallback` when absent.
  [[nodiscard]] std::vector<double> numbers(const char* key, const std::vector<double>& fallback) const;
  [[nodiscard]] std::vector<int> integers(const char* key, const std::vector<int>& fallback) const;
  [[nodiscard]] std::vector<std::string> texts(const char* key, const std::vector<std::string>& fallback) const;
  /// A list of lists of strings ([[a, b], [c, d]]); empty when absent.
  [[nodiscard]] std::vector<std::vector<std::string>> textRows(const char* key) const;
  /// Exactly `size` finite numbers; required.
  [[nodiscard]] Eigen::VectorXd vector(const char* key, int size) const;
  /// [x, y, z], finite; required, or `fallback` when absent.
  [[nodiscard]] Eigen::Vector3d vec3(const char* key) const;
  [[nodiscard]] Eigen::Vector3d vec3(const char* key, const Eigen::Vector3d& fallback) const;
  /// A unit quaternion [w, x, y, z] (norm within 1e-3 of 1, normalised); required, or `fallback`.
  [[nodiscard]] Eigen::Quaterniond quatWxyz(const char* key) const;
  [[nodiscard]] Eigen::Quaterniond quatWxyz(const char* key, const Eigen::Quaterniond& fallback) const;

  /// The map under `key` (empty when absent).
  [[nodiscard]] YamlMap map(const char* key) const;
  /// The list of maps under `key`, shown as "key[i]" (empty when absent). With `scalar_key`, an
  /// entry given as a plain value stands for the map {scalar_key: value}.
  [[nodiscard]] std::vector<YamlMap> maps(const char* key, const char* scalar_key = nullptr) const;

 private:
  struct Node;  // yaml-cpp's node of this map, or none for an empty one
  YamlMap(std::shared_ptr<const Node> node, std::string path);

  std::shared_ptr<const Node> node_;
  std::string path_;
};

}  // namespace cosmik::config
