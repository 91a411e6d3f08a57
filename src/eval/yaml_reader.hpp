#pragma once
/// @file yaml_reader.hpp
/// Internal to the eval module: the strict YAML reading of the evaluation config, shared by its
/// sections (config_yaml.cpp and the studies that parse their own section). Not installed.

#include "arplace/error.hpp"
#include "arplace/eval/placement.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace arplace::eval_yaml {

// The conventions of the gather and scene configs (io/gather_config_yaml.cpp): strict maps, numbers
// in the YAML 1.2 core schema, messages "source: field.path: problem (line L, column C)".

inline std::string quoteForMessage(const std::string& s) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : s[i];
  }
  if (s.size() > kMax) out += "...";
  return out + "'";
}

inline std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return quoteForMessage(n.Scalar());
    case YAML::NodeType::Sequence: return "a sequence of " + std::to_string(n.size()) + " entries";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

inline std::string location(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.is_null()) return "";
  return " (line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ")";
}

inline std::string join(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

inline std::string at(std::string_view path, std::size_t i) { return std::string(path) + "[" + std::to_string(i) + "]"; }

inline bool parseDouble(std::string_view text, double& out) {
  std::string_view t = text;
  bool negative = false;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    negative = t.front() == '-';
    t.remove_prefix(1);
  }
  if (t.empty() || t.front() == '+' || t.front() == '-') return false;
  double v = 0.0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (res.ptr != t.data() + t.size() || res.ec != std::errc()) return false;
  out = negative ? -v : v;
  return true;
}

class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem, const YAML::Node& node) const {
    throw InvalidInput(source_, field, problem + location(node));
  }

  static bool plainOrNumericTag(const YAML::Node& n) {
    const std::string& tag = n.Tag();
    return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
  }

  double number(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar() || !plainOrNumericTag(n)) fail(path, "expected a number, got " + describe(n), n);
    double v = 0.0;
    if (!parseDouble(n.Scalar(), v) || !std::isfinite(v)) fail(path, "expected a finite number, got " + describe(n), n);
    return v;
  }

  double nonNegative(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (v < 0.0) fail(path, "must be >= 0, got " + describe(n), n);
    return v;
  }

  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v > 0.0)) fail(path, "must be > 0, got " + describe(n), n);
    return v;
  }

  std::int64_t integer(const YAML::Node& n, const std::string& path, std::int64_t lo, std::int64_t hi) const {
    if (!n.IsScalar() || !plainOrNumericTag(n)) fail(path, "expected an integer, got " + describe(n), n);
    std::string_view t = n.Scalar();
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    std::int64_t v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
      fail(path, "expected an integer, got " + describe(n), n);
    if (v < lo || v > hi)
      fail(path, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + describe(n), n);
    return v;
  }

  std::uint64_t unsignedInteger(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar() || !plainOrNumericTag(n)) fail(path, "expected a non-negative integer, got " + describe(n), n);
    std::string_view t = n.Scalar();
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    std::uint64_t v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
      fail(path, "expected a non-negative 64-bit integer, got " + describe(n), n);
    return v;
  }

  std::string name(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a string, got " + describe(n), n);
    if (n.Scalar().empty()) fail(path, "must not be empty", n);
    return n.Scalar();
  }

  std::vector<YAML::Node> sequence(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) fail(path, "expected a sequence, got " + describe(n), n);
    std::vector<YAML::Node> out;
    for (const YAML::Node& e : n) out.push_back(e);
    return out;
  }

  /// [min, max] or a single number (min = max).
  UniformRange range(const YAML::Node& n, const std::string& path) const {
    if (n.IsScalar()) {
      const double v = number(n, path);
      return {v, v};
    }
    const auto s = sequence(n, path);
    if (s.size() != 2) fail(path, "expected [min, max] (2 numbers), got " + std::to_string(s.size()) + " entries", n);
    UniformRange r{number(s[0], at(path, 0)), number(s[1], at(path, 1))};
    if (r.min > r.max) fail(path, "min " + s[0].Scalar() + " must be <= max " + s[1].Scalar(), n);
    return r;
  }

  /// A list of standard deviations (>= 0, at most 100 levels) or a single number.
  std::vector<double> sigmas(const YAML::Node& n, const std::string& path) const {
    if (n.IsScalar()) return {nonNegative(n, path)};
    const auto s = sequence(n, path);
    if (s.empty()) fail(path, "at least one level", n);
    if (s.size() > 100) fail(path, "at most 100 levels, got " + std::to_string(s.size()), n);
    std::vector<double> out;
    for (std::size_t i = 0; i < s.size(); ++i) out.push_back(nonNegative(s[i], at(path, i)));
    return out;
  }

 private:
  std::string_view source_;
};

class MapView {
 public:
  MapView(const Reader& r, const YAML::Node& node, std::string path, std::initializer_list<std::string_view> allowed)
      : reader_(r), node_(node), path_(std::move(path)) {
    if (!node.IsMap()) reader_.fail(path_.empty() ? "(top level)" : path_, "expected a map, got " + describe(node), node);
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) reader_.fail(path_, "field names must be strings, got " + describe(key), key);
      const std::string& k = key.Scalar();
      if (std::find(allowed.begin(), allowed.end(), std::string_view(k)) == allowed.end()) {
        std::string known;
        for (std::string_view a : allowed) known += (known.empty() ? "" : ", ") + std::string(a);
        reader_.fail(join(path_, k), "unknown field (known fields: " + known + ")", key);
      }
      for (const auto& e : entries_)
        if (e.first == k) reader_.fail(join(path_, k), "duplicate field", key);
      entries_.emplace_back(k, it->second);
    }
  }

  std::optional<YAML::Node> get(std::string_view key) const {
    for (const auto& e : entries_)
      if (e.first == key && !e.second.IsNull()) return e.second;
    return std::nullopt;
  }

  YAML::Node require(std::string_view key) const {
    for (const auto& e : entries_)
      if (e.first == key && !e.second.IsNull()) return e.second;
    reader_.fail(join(path_, key), "missing field", node_);
  }

  std::string path(std::string_view key) const { return join(path_, key); }
  std::size_t size() const { return entries_.size(); }
  const std::pair<std::string, YAML::Node>& entry(std::size_t i) const { return entries_[i]; }

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};


}  // namespace arplace::eval_yaml
