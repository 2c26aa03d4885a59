#include "daemon/config/yaml_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cosmik::daemon {
namespace {

std::string shown(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

template <class T>
T convert(const YAML::Node& n, const std::string& key, const char* expected) {
  if (!n.IsScalar()) throw std::invalid_argument(key + ": expected " + expected + ", got " + shown(n));
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    throw std::invalid_argument(key + ": expected " + expected + ", got " + shown(n));
  }
}

template <class T>
std::vector<T> convertList(const YAML::Node& n, const std::string& key, const char* expected) {
  if (!n.IsSequence()) throw std::invalid_argument(key + ": expected a list of " + std::string(expected) + ", got " + shown(n));
  std::vector<T> out;
  for (std::size_t i = 0; i < n.size(); ++i)
    out.push_back(convert<T>(n[i], key + "[" + std::to_string(i) + "]", expected));
  return out;
}

}  // namespace

YamlMap::YamlMap(const YAML::Node& node, std::string path)
    // yaml-cpp's node for a missing key throws on most queries: keep a plain null node instead.
    : node_(node.IsDefined() ? node : YAML::Node()), path_(std::move(path)) {
  if (!node_.IsNull() && !node_.IsMap())
    throw std::invalid_argument(path_ + ": expected a map, got " + shown(node_));
}

bool YamlMap::has(const char* key) const { return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull(); }

std::string YamlMap::keyPath(const char* key) const {
  // The top level ("file.yaml:") is followed by a space, deeper levels by a dot.
  return path_ + (path_.ends_with(':') ? " " : ".") + key;
}

void YamlMap::fail(const char* key, const std::string& why) const { throw std::invalid_argument(keyPath(key) + ": " + why); }

double YamlMap::number(const char* key, double fallback) const {
  return has(key) ? convert<double>(node_[key], keyPath(key), "a number") : fallback;
}

int YamlMap::integer(const char* key, int fallback) const {
  return has(key) ? convert<int>(node_[key], keyPath(key), "a whole number") : fallback;
}

bool YamlMap::boolean(const char* key, bool fallback) const {
  return has(key) ? convert<bool>(node_[key], keyPath(key), "true or false") : fallback;
}

std::string YamlMap::text(const char* key, const std::string& fallback) const {
  return has(key) ? convert<std::string>(node_[key], keyPath(key), "a string") : fallback;
}

std::vector<double> YamlMap::numbers(const char* key, const std::vector<double>& fallback) const {
  return has(key) ? convertList<double>(node_[key], keyPath(key), "numbers") : fallback;
}

std::vector<int> YamlMap::integers(const char* key, const std::vector<int>& fallback) const {
  return has(key) ? convertList<int>(node_[key], keyPath(key), "whole numbers") : fallback;
}

double YamlMap::positive(const char* key, double fallback, bool allow_zero) const {
  const double v = number(key, fallback);
  if (!(allow_zero ? v >= 0.0 : v > 0.0) || !std::isfinite(v))
    fail(key, std::string("must be ") + (allow_zero ? ">= 0" : "> 0") + ", got " + std::to_string(v));
  return v;
}

std::string YamlMap::choice(const char* key, const std::string& fallback, std::initializer_list<const char*> choices) const {
  const std::string v = text(key, fallback);
  std::string all;
  for (const char* c : choices) {
    if (v == c) return v;
    all += (all.empty() ? "" : ", ") + std::string(c);
  }
  fail(key, "expected one of " + all + ", got '" + v + "'");
}

YAML::Node YamlMap::require(const char* key) const {
  if (!has(key)) fail(key, "required");
  return node_[key];
}

YamlMap YamlMap::map(const char* key) const { return YamlMap(node(key), keyPath(key)); }

YAML::Node YamlMap::node(const char* key) const { return has(key) ? node_[key] : YAML::Node(); }

void YamlMap::rejectUnknown(std::initializer_list<const char*> known) const {
  if (!node_.IsMap()) return;
  std::vector<std::string> seen;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    // yaml-cpp keeps one of two equal keys without a word: the other's settings would be lost.
    if (std::find(seen.begin(), seen.end(), k) != seen.end()) throw std::invalid_argument(keyPath(k.c_str()) + ": given twice");
    seen.push_back(k);
    if (std::none_of(known.begin(), known.end(), [&](const char* c) { return k == c; })) {
      std::string all;
      for (const char* c : known) all += (all.empty() ? "" : ", ") + std::string(c);
      throw std::invalid_argument(keyPath(k.c_str()) + ": unknown key (known: " + all + ")");
    }
  }
}

}  // namespace cosmik::daemon
