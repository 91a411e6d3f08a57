#pragma once
/// @file strict_yaml.hpp
/// The strict YAML reading of every YAML format of the project: the scene, robot, model-catalog
/// files (io), the gathering configuration (sim) and the evaluation config (eval). Maps name their
/// known fields and reject unknown or duplicate ones; numbers are plain scalars of the YAML 1.2
/// core schema (a quoted "1.5" is a string, not a number); every error is an InvalidInput
/// "source: field.path: problem (line L, column C)" whose problem quotes the offending value.

#include "arplace/base/error.hpp"
#include "arplace/base/text.hpp"
#include "arplace/base/types.hpp"
#include "arplace/geometry/pose.hpp"

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace arplace::io::yaml {

/// Shortest text that reads back to the same double: plain decimals for 1e-6 <= |v| < 1e15
/// (0.0004, not 4e-04), exponents beyond; the YAML spellings .nan, .inf and -.inf.
std::string formatNumber(double v);

/// A YAML scalar that reads back to exactly `s` as a string: plain when that is safe (letters,
/// digits, _ . / - and not a null word or a leading -), else double-quoted with \\, \" and \xNN
/// escapes.
std::string formatString(const std::string& s);

enum class NumberParse { Ok, NotANumber, OutOfRange };

/// Parses a YAML 1.2 core-schema number: decimal with optional sign and exponent, or .inf / .nan
/// (also .Inf, .INF, .NaN, .NAN). OutOfRange for a decimal beyond a double (1e999).
NumberParse parseDouble(std::string_view text, double& out);

/// A node for a message: null, a quoted scalar of at most 40 characters (control characters as
/// '?'), "a scalar of N characters" beyond (never its content), "a sequence of N entries", "a map".
std::string describe(const YAML::Node& n);

/// " (line L, column C)" of the node, 1-based; "" when yaml-cpp knows no position.
std::string location(const YAML::Node& n);

/// "path.key", or "key" at the top level.
std::string join(std::string_view path, std::string_view key);

/// "path[i]".
std::string at(std::string_view path, std::size_t i);

/// The deepest nesting of sequences and maps a file may have (the project's formats need about 6).
inline constexpr int kMaxNestingDepth = 64;

/// The single document of `text`. yaml-cpp's LoadAll never ends on some inputs (a stray top-level
/// ',' yields empty documents forever), so documents are counted with a capped event pass, which
/// also refuses nesting deeper than kMaxNestingDepth, and only the first is loaded. `expected`
/// completes "empty document (expected ...)".
/// @throws InvalidInput naming `source` for a syntax error (with line and column), no document or
///         more than one, or nesting too deep
YAML::Node loadSingleDocument(const std::string& text, std::string_view source, std::string_view expected);

/// Reads typed values out of nodes; `path` arguments are the dotted field paths for messages.
class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  std::string_view source() const { return source_; }

  /// @throws InvalidInput "source: field: problem (line L, column C)"
  [[noreturn]] void fail(const std::string& field, const std::string& problem, const YAML::Node& node) const;

  /// A finite number (a plain scalar; quoted scalars and explicit string tags are strings).
  double number(const YAML::Node& n, const std::string& path) const;
  /// A finite number > 0.
  double positive(const YAML::Node& n, const std::string& path) const;
  /// A finite number >= 0.
  double nonNegative(const YAML::Node& n, const std::string& path) const;
  /// An integer in [lo, hi]; "3.0" and "1e3" are accepted, "3.5" is not.
  std::int64_t integer(const YAML::Node& n, const std::string& path, std::int64_t lo, std::int64_t hi) const;
  /// An unsigned 64-bit integer (seeds): all of 0..18446744073709551615 exactly, or an integral
  /// "1e3" / "5.0" below 9e15.
  std::uint64_t unsignedInteger(const YAML::Node& n, const std::string& path) const;
  /// A plain true / True / TRUE or false / False / FALSE (YAML 1.2 core schema; "true" in quotes
  /// is a string).
  bool boolean(const YAML::Node& n, const std::string& path) const;
  /// Any scalar, as written.
  std::string string(const YAML::Node& n, const std::string& path) const;
  /// A non-empty scalar.
  std::string name(const YAML::Node& n, const std::string& path) const;
  /// A file path: a non-empty scalar without a NUL byte (which the system would cut the path at).
  std::string filePath(const YAML::Node& n, const std::string& path) const;
  /// The `version` field of a file format: an integer that must be 1.
  void version(const YAML::Node& n) const;

  /// The entries of a sequence.
  std::vector<YAML::Node> sequence(const YAML::Node& n, const std::string& path) const;
  /// A sequence of exactly `size` entries; `what` shows the expected shape ("[x, y, yaw]").
  std::vector<YAML::Node> sequence(const YAML::Node& n, const std::string& path, std::size_t size,
                                   const char* what) const;
  /// Two numbers [x, y] (`what` names them in messages).
  Vector2 point(const YAML::Node& n, const std::string& path, const char* what = "[x, y]") const;
  /// Three numbers as written (`what` names them in messages, "[x, y, z]").
  Eigen::Vector3d triple(const YAML::Node& n, const std::string& path, const char* what) const;
  /// A planar pose [x, y, yaw], yaw normalised to (-pi, pi].
  Pose2 pose(const YAML::Node& n, const std::string& path) const;
  /// A square matrix of numbers, rows as sequences, of one of the sizes in `allowed`, symmetric and
  /// positive semi-definite (geometry/covariance.hpp).
  Eigen::MatrixXd covariance(const YAML::Node& n, const std::string& path, std::initializer_list<int> allowed) const;

  /// The entries of a map whose keys the file chooses (type or grasp names): non-empty strings,
  /// each once, in file order.
  std::vector<std::pair<std::string, YAML::Node>> namedEntries(const YAML::Node& n, const std::string& path) const;

 private:
  std::string_view source_;
};

/// The entries of one YAML map with a fixed set of field names: keys checked to be known strings,
/// each once; kept in file order.
class MapView {
 public:
  /// @throws InvalidInput when `node` is not a map or has an unknown, non-string or duplicate key
  MapView(const Reader& r, const YAML::Node& node, std::string path, std::initializer_list<std::string_view> allowed);

  /// The value of `key`; nullopt when absent or null (an optional field left empty).
  std::optional<YAML::Node> get(std::string_view key) const;
  bool has(std::string_view key) const { return get(key).has_value(); }
  /// The value of `key`. @throws InvalidInput "missing field" when absent, "must not be empty"
  ///         when null
  YAML::Node require(std::string_view key) const;

  /// The field path of `key` ("robot.pose").
  std::string path(std::string_view key) const { return join(path_, key); }
  const std::string& path() const { return path_; }
  const YAML::Node& node() const { return node_; }
  std::size_t size() const { return entries_.size(); }
  const std::pair<std::string, YAML::Node>& entry(std::size_t i) const { return entries_[i]; }

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

/// Loads the single document of `yaml` (loadSingleDocument) and returns `parse(reader, root)`;
/// whatever yaml-cpp throws while the tree is walked becomes InvalidInput "malformed YAML".
template <class Parse>
auto parseDocument(std::string_view yaml, std::string_view source, std::string_view expected, Parse&& parse) {
  const Reader reader(source);
  try {
    return parse(reader, loadSingleDocument(std::string(yaml), source, expected));
  } catch (const YAML::Exception& e) {
    throw InvalidInput(source, "", std::string("malformed YAML: ") + e.what());
  }
}

}  // namespace arplace::io::yaml
