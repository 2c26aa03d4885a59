#include "planner/config/yaml_map.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace cosmik::config {

struct YamlMap::Node {
  YAML::Node yaml;
};

namespace {

[[noreturn]] void throwAt(const std::string& key_path, const std::string& why) {
  throw std::invalid_argument(key_path + ": " + why);
}

std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

template <class T>
T convert(const YAML::Node& n, const std::string& key_path, const char* expected) {
  if (!n.IsScalar()) throwAt(key_path, std::string("expected ") + expected + ", got " + shown(n));
  T value{};
  try {
    value = n.as<T>();
  } catch (const YAML::Exception&) {
    throwAt(key_path, std::string("expected ") + expected + ", got " + shown(n));
  }
  if constexpr (std::is_floating_point_v<T>)
    if (!std::isfinite(value)) throwAt(key_path, "must be finite, got " + shown(n));
  return value;
}

template <class T>
std::vector<T> convertList(const YAML::Node& n, const std::string& key_path, const char* expected_list,
                           const char* expected_entry) {
  if (!n.IsSequence()) throwAt(key_path, std::string("expected a list of ") + expected_list + ", got " + shown(n));
  std::vector<T> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(convert<T>(n[i], key_path + "[" + std::to_string(i) + "]", expected_entry));
  return out;
}

YAML::Node parsed(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throwAt(name, std::string("not valid YAML: ") + e.what());
  }
}

std::string shownNumber(double x) {
  std::ostringstream os;
  os << x;
  return os.str();
}

std::string joined(const std::vector<std::string>& names) {
  std::string all;
  for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

}  // namespace

YamlMap YamlMap::loadFile(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throwAt(path, "cannot read the file");
  } catch (const YAML::Exception& e) {
    throwAt(path, std::string("not valid YAML: ") + e.what());
  }
  return YamlMap(std::make_shared<const Node>(Node{root}), path + ":");
}

YamlMap YamlMap::parse(const std::string& text, const std::string& name) {
  return YamlMap(std::make_shared<const Node>(Node{parsed(text, name)}), name + ":");
}

YamlMap YamlMap::parseOverride(const std::string& key_equals_value, const std::string& name) {
  const std::size_t eq = key_equals_value.find('=');
  if (eq == std::string::npos || eq == 0) throwAt(name, "'" + key_equals_value + "': expected KEY=VALUE");
  YAML::Node value = parsed(key_equals_value.substr(eq + 1), name + " " + key_equals_value.substr(0, eq));
  // Innermost first: "a.b=1" becomes {a: {b: 1}}.
  std::string key = key_equals_value.substr(0, eq);
  for (std::size_t dot = key.rfind('.'); dot != std::string::npos; dot = key.rfind('.')) {
    YAML::Node inner;
    inner[key.substr(dot + 1)] = value;
    value = inner;
    key.resize(dot);
  }
  YAML::Node root;
  root[key] = value;
  return YamlMap(std::make_shared<const Node>(Node{root}), name + ":");
}

YamlMap::YamlMap(std::string path) : path_(std::move(path)) {}

YamlMap::YamlMap(std::shared_ptr<const Node> node, std::string path) : path_(std::move(path)) {
  const YAML::Node& n = node->yaml;
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsMap()) fail("expected a map, got " + shown(n));
  std::vector<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) fail("expected plain keys, got " + shown(kv.first) + " as a key");
    const std::string& k = kv.first.Scalar();
    if (std::find(seen.begin(), seen.end(), k) != seen.end()) fail(k.c_str(), "given twice");
    seen.push_back(k);
  }
  node_ = std::move(node);
}

bool YamlMap::has(const char* key) const {
  if (!node_) return false;
  const YAML::Node v = node_->yaml[key];
  return v.IsDefined() && !v.IsNull();
}

std::vector<std::string> YamlMap::keys() const {
  std::vector<std::string> out;
  if (node_)
    for (const auto& kv : node_->yaml) out.push_back(kv.first.Scalar());
  return out;
}

std::string YamlMap::keyPath(const char* key) const {
  // The top level ("file.yaml:") is followed by a space, deeper levels by a dot.
  return path_ + (path_.ends_with(':') ? " " : ".") + key;
}

void YamlMap::fail(const char* key, const std::string& why) const { throwAt(keyPath(key), why); }

void YamlMap::fail(const std::string& why) const {
  throw std::invalid_argument(path_ + (path_.ends_with(':') ? " " : ": ") + why);
}

void YamlMap::require(const char* key) const {
  if (!has(key)) fail(key, "required");
}

void YamlMap::rejectUnknown(std::initializer_list<const char*> known) const {
  rejectUnknown(std::vector<std::string>(known.begin(), known.end()));
}

void YamlMap::rejectUnknown(const std::vector<std::string>& known) const {
  for (const std::string& k : keys())
    if (std::find(known.begin(), known.end(), k) == known.end())
      fail(k.c_str(), "unknown key (known: " + joined(known) + ")");
}

double YamlMap::number(const char* key, double fallback) const {
  return has(key) ? convert<double>(node_->yaml[key], keyPath(key), "a number") : fallback;
}

double YamlMap::number(const char* key) const {
  require(key);
  return number(key, 0.0);
}

int YamlMap::integer(const char* key, int fallback) const {
  return has(key) ? convert<int>(node_->yaml[key], keyPath(key), "a whole number") : fallback;
}

std::int64_t YamlMap::integer64(const char* key, std::int64_t fallback) const {
  return has(key) ? convert<std::int64_t>(node_->yaml[key], keyPath(key), "a whole number") : fallback;
}

std::uint64_t YamlMap::unsigned64(const char* key, std::uint64_t fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node n = node_->yaml[key];
  // yaml-cpp wraps "-1" around to 2^64 - 1.
  if (n.IsScalar() && n.Scalar().starts_with('-')) fail(key, "expected a whole number >= 0, got " + shown(n));
  return convert<std::uint64_t>(n, keyPath(key), "a whole number >= 0");
}

bool YamlMap::boolean(const char* key, bool fallback) const {
  return has(key) ? convert<bool>(node_->yaml[key], keyPath(key), "true or false") : fallback;
}

std::string YamlMap::text(const char* key, const std::string& fallback) const {
  return has(key) ? convert<std::string>(node_->yaml[key], keyPath(key), "a string") : fallback;
}

std::string YamlMap::text(const char* key) const {
  require(key);
  std::string v = text(key, "");
  if (v.empty()) fail(key, "must not be empty");
  return v;
}

double YamlMap::positive(const char* key, double fallback, bool allow_zero) const {
  const double v = number(key, fallback);
  if (!(allow_zero ? v >= 0.0 : v > 0.0) || !std::isfinite(v))
    fail(key, std::string("must be ") + (allow_zero ? ">= 0" : "> 0") + ", got " + shownNumber(v));
  return v;
}

double YamlMap::positive(const char* key) const {
  // Required: the fallback would otherwise fail as "must be > 0, got 0", which hides the cause.
  require(key);
  return positive(key, 0.0);
}

std::string YamlMap::choice(const char* key, const std::string& fallback, std::initializer_list<const char*> choices) const {
  const std::string v = text(key, fallback);
  for (const char* c : choices)
    if (v == c) return v;
  fail(key, "expected one of " + joined(std::vector<std::string>(choices.begin(), choices.end())) + ", got '" + v + "'");
}

std::vector<double> YamlMap::numbers(const char* key, const std::vector<double>& fallback) const {
  return has(key) ? convertList<double>(node_->yaml[key], keyPath(key), "numbers", "a number") : fallback;
}

std::vector<int> YamlMap::integers(const char* key, const std::vector<int>& fallback) const {
  return has(key) ? convertList<int>(node_->yaml[key], keyPath(key), "whole numbers", "a whole number") : fallback;
}

std::vector<std::string> YamlMap::texts(const char* key, const std::vector<std::string>& fallback) const {
  return has(key) ? convertList<std::string>(node_->yaml[key], keyPath(key), "strings", "a string") : fallback;
}

std::vector<std::vector<std::string>> YamlMap::textRows(const char* key) const {
  std::vector<std::vector<std::string>> rows;
  if (!has(key)) return rows;
  const YAML::Node n = node_->yaml[key];
  if (!n.IsSequence()) fail(key, "expected a list of lists, got " + shown(n));
  for (std::size_t i = 0; i < n.size(); ++i)
    rows.push_back(convertList<std::string>(n[i], keyPath(key) + "[" + std::to_string(i) + "]", "strings", "a string"));
  return rows;
}

Eigen::VectorXd YamlMap::vector(const char* key, int size) const {
  require(key);
  const YAML::Node n = node_->yaml[key];
  const std::string expected = std::to_string(size) + (size == 3 ? " numbers [x, y, z]" : " numbers");
  if (!n.IsSequence()) fail(key, "expected a list of " + expected + ", got " + shown(n));
  if (static_cast<int>(n.size()) != size) fail(key, "expected a list of " + expected + ", got " + std::to_string(n.size()));
  const std::vector<double> v = numbers(key, {});
  return Eigen::Map<const Eigen::VectorXd>(v.data(), size);
}

Eigen::Vector3d YamlMap::vec3(const char* key) const { return vector(key, 3); }

Eigen::Vector3d YamlMap::vec3(const char* key, const Eigen::Vector3d& fallback) const {
  return has(key) ? vec3(key) : fallback;
}

Eigen::Quaterniond YamlMap::quatWxyz(const char* key) const {
  require(key);
  const std::vector<double> q = numbers(key, {});
  if (q.size() != 4) fail(key, "expected a unit quaternion [w, x, y, z], got " + std::to_string(q.size()) + " numbers");
  const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  if (!(std::abs(quat.norm() - 1.0) <= 1e-3))
    fail(key, "expected a unit quaternion [w, x, y, z], its norm is " + shownNumber(quat.norm()));
  return quat.normalized();
}

Eigen::Quaterniond YamlMap::quatWxyz(const char* key, const Eigen::Quaterniond& fallback) const {
  return has(key) ? quatWxyz(key) : fallback;
}

YamlMap YamlMap::map(const char* key) const {
  if (!has(key)) return YamlMap(keyPath(key));
  return YamlMap(std::make_shared<const Node>(Node{node_->yaml[key]}), keyPath(key));
}

std::vector<YamlMap> YamlMap::maps(const char* key, const char* scalar_key) const {
  std::vector<YamlMap> out;
  if (!has(key)) return out;
  const YAML::Node n = node_->yaml[key];
  if (!n.IsSequence()) fail(key, "expected a list, got " + shown(n));
  for (std::size_t i = 0; i < n.size(); ++i) {
    YAML::Node entry = n[i];
    if (scalar_key != nullptr && entry.IsScalar()) {
      YAML::Node expanded;
      expanded[scalar_key] = entry;
      entry = expanded;
    } else if (!entry.IsMap()) {
      throwAt(keyPath(key) + "[" + std::to_string(i) + "]", "expected a map, got " + shown(entry));
    }
    out.push_back(YamlMap(std::make_shared<const Node>(Node{entry}), keyPath(key) + "[" + std::to_string(i) + "]"));
  }
  return out;
}

}  // namespace cosmik::config
