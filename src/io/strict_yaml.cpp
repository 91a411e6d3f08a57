#include "arplace/io/strict_yaml.hpp"

#include "arplace/geometry/covariance.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

namespace arplace::io::yaml {
namespace {

// Quoted scalars ("1.5") and explicit string tags are strings, not numbers.
bool plainOrNumericTag(const YAML::Node& n) {
  const std::string& tag = n.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

// An integral double small enough to be exact (|d| < 9e15), for "1e3" and "3.0" as integers.
bool integralDouble(const std::string& text, double& d) {
  return parseDouble(text, d) == NumberParse::Ok && std::isfinite(d) && d == std::floor(d) && std::abs(d) < 9.0e15;
}

// The longest scalar describe() quotes.
constexpr std::size_t kMaxQuotedScalar = 40;

// " (line L, column C)" of a mark, 1-based.
std::string location(const YAML::Mark& m) {
  return " (line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ")";
}

// Counts documents without building them and refuses nesting deeper than kMaxNestingDepth before
// yaml-cpp's own recursion does (loadSingleDocument).
class DocumentCounter : public YAML::EventHandler {
 public:
  explicit DocumentCounter(std::string_view source) : source_(source) {}
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    enter(m);
  }
  void OnSequenceEnd() override { --depth_; }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    enter(m);
  }
  void OnMapEnd() override { --depth_; }

 private:
  void enter(const YAML::Mark& m) {
    if (++depth_ > kMaxNestingDepth)
      throw InvalidInput(source_, "",
                         "nested too deep: more than " + std::to_string(kMaxNestingDepth) +
                             " levels of sequences and maps" + location(m));
  }
  std::string_view source_;
  int depth_ = 0;
};

}  // namespace

std::string formatString(const std::string& s) {
  const auto plainChar = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '/' || c == '-';
  };
  const bool nullWord = s == "~" || s == "null" || s == "Null" || s == "NULL";
  bool plain = !s.empty() && s.front() != '-' && !nullWord;
  for (char c : s) plain = plain && plainChar(c);
  if (plain) return s;
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out = "\"";
  for (char c : s) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 0xf];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string formatNumber(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[400];
  const double a = std::abs(v);
  const auto res = (a == 0.0 || (a >= 1e-6 && a < 1e15))
                       ? std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed)
                       : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

NumberParse parseDouble(std::string_view text, double& out) {
  std::string_view t = text;
  bool negative = false;
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) {
    negative = t.front() == '-';
    t.remove_prefix(1);
  }
  if (t == ".inf" || t == ".Inf" || t == ".INF") {
    out = negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    return NumberParse::Ok;
  }
  if (t == ".nan" || t == ".NaN" || t == ".NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return NumberParse::Ok;
  }
  if (t.empty() || t.front() == '+' || t.front() == '-') return NumberParse::NotANumber;
  double v = 0.0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v, std::chars_format::general);
  if (res.ptr != t.data() + t.size()) return NumberParse::NotANumber;
  if (res.ec == std::errc::result_out_of_range) return NumberParse::OutOfRange;
  if (res.ec != std::errc()) return NumberParse::NotANumber;
  out = negative ? -v : v;
  return NumberParse::Ok;
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar:
      // Longer values are not quoted: a foreign file given where YAML is expected is one long
      // scalar, and its content does not belong in a message.
      if (n.Scalar().size() > kMaxQuotedScalar) return "a scalar of " + std::to_string(n.Scalar().size()) + " characters";
      return quoteForMessage(n.Scalar());
    case YAML::NodeType::Sequence: return "a sequence of " + std::to_string(n.size()) + " entries";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string location(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.is_null()) return "";
  return location(m);
}

std::string join(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

std::string at(std::string_view path, std::size_t i) { return std::string(path) + "[" + std::to_string(i) + "]"; }

YAML::Node loadSingleDocument(const std::string& text, std::string_view source, std::string_view expected) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter(source);
    int documents = 0;
    while (documents < 2 && parser.HandleNextDocument(counter)) ++documents;
    if (documents == 0) throw InvalidInput(source, "", "empty document (expected " + std::string(expected) + ")");
    if (documents > 1)
      throw InvalidInput(source, "",
                         "expected one YAML document, found more (a '---' separator, or a stray ',' at the top level)");
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null())
      where = " at line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
    throw InvalidInput(source, "", "not valid YAML" + where + ": " + e.msg);
  }
}

// ---------------------------------------------------------------------------------------------
// Reader

void Reader::fail(const std::string& field, const std::string& problem, const YAML::Node& node) const {
  throw InvalidInput(source_, field, problem + location(node));
}

double Reader::number(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar()) fail(path, "expected a number, got " + describe(n), n);
  if (!plainOrNumericTag(n)) fail(path, "expected a number, got the string " + describe(n), n);
  double v = 0.0;
  switch (parseDouble(n.Scalar(), v)) {
    case NumberParse::NotANumber: fail(path, "expected a number, got " + describe(n), n);
    case NumberParse::OutOfRange: fail(path, "number out of range: " + describe(n), n);
    case NumberParse::Ok: break;
  }
  if (!std::isfinite(v)) fail(path, "not a finite number: " + describe(n), n);
  return v;
}

double Reader::positive(const YAML::Node& n, const std::string& path) const {
  const double v = number(n, path);
  if (!(v > 0.0)) fail(path, "must be > 0, got " + describe(n), n);
  return v;
}

double Reader::nonNegative(const YAML::Node& n, const std::string& path) const {
  const double v = number(n, path);
  if (v < 0.0) fail(path, "must be >= 0, got " + describe(n), n);
  return v;
}

std::int64_t Reader::integer(const YAML::Node& n, const std::string& path, std::int64_t lo, std::int64_t hi) const {
  if (!n.IsScalar()) fail(path, "expected an integer, got " + describe(n), n);
  if (!plainOrNumericTag(n)) fail(path, "expected an integer, got the string " + describe(n), n);
  std::string_view t = n.Scalar();
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::int64_t v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec != std::errc() || res.ptr != t.data() + t.size()) {
    double d = 0.0;
    if (!integralDouble(n.Scalar(), d)) fail(path, "expected an integer, got " + describe(n), n);
    v = static_cast<std::int64_t>(d);
  }
  if (v < lo || v > hi)
    fail(path, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + describe(n), n);
  return v;
}

std::uint64_t Reader::unsignedInteger(const YAML::Node& n, const std::string& path) const {
  const std::string expected = "expected a non-negative 64-bit integer, got ";
  if (!n.IsScalar()) fail(path, expected + describe(n), n);
  if (!plainOrNumericTag(n)) fail(path, expected + "the string " + describe(n), n);
  std::string_view t = n.Scalar();
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::uint64_t v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (res.ec == std::errc() && res.ptr == t.data() + t.size()) return v;
  double d = 0.0;
  if (integralDouble(n.Scalar(), d) && d >= 0.0) return static_cast<std::uint64_t>(d);
  fail(path, expected + describe(n), n);
}

bool Reader::boolean(const YAML::Node& n, const std::string& path) const {
  if (n.IsScalar() && (n.Tag() == "?" || n.Tag() == "tag:yaml.org,2002:bool")) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(path, "expected true or false, got " + describe(n), n);
}

std::string Reader::string(const YAML::Node& n, const std::string& path) const {
  if (!n.IsScalar()) fail(path, "expected a string, got " + describe(n), n);
  return n.Scalar();
}

std::string Reader::name(const YAML::Node& n, const std::string& path) const {
  std::string s = string(n, path);
  if (s.empty()) fail(path, "must not be empty", n);
  return s;
}

std::string Reader::filePath(const YAML::Node& n, const std::string& path) const {
  std::string s = name(n, path);
  if (s.find('\0') != std::string::npos) fail(path, "the path contains a NUL byte: " + describe(n), n);
  return s;
}

void Reader::version(const YAML::Node& n) const {
  constexpr auto kMin = std::numeric_limits<std::int64_t>::min(), kMax = std::numeric_limits<std::int64_t>::max();
  if (integer(n, "version", kMin, kMax) != 1) fail("version", "unsupported version " + describe(n) + " (expected 1)", n);
}

std::vector<YAML::Node> Reader::sequence(const YAML::Node& n, const std::string& path) const {
  if (!n.IsSequence()) fail(path, "expected a sequence, got " + describe(n), n);
  std::vector<YAML::Node> out;
  out.reserve(n.size());
  for (const YAML::Node& e : n) out.push_back(e);
  return out;
}

std::vector<YAML::Node> Reader::sequence(const YAML::Node& n, const std::string& path, std::size_t size,
                                         const char* what) const {
  std::vector<YAML::Node> out = sequence(n, path);
  if (out.size() != size)
    fail(path,
         std::string("expected ") + what + " (" + std::to_string(size) + " numbers), got " +
             std::to_string(out.size()) + " entries",
         n);
  return out;
}

Vector2 Reader::point(const YAML::Node& n, const std::string& path, const char* what) const {
  const auto s = sequence(n, path, 2, what);
  return {number(s[0], at(path, 0)), number(s[1], at(path, 1))};
}

Eigen::Vector3d Reader::triple(const YAML::Node& n, const std::string& path, const char* what) const {
  const auto s = sequence(n, path, 3, what);
  return {number(s[0], at(path, 0)), number(s[1], at(path, 1)), number(s[2], at(path, 2))};
}

Pose2 Reader::pose(const YAML::Node& n, const std::string& path) const {
  const Eigen::Vector3d v = triple(n, path, "[x, y, yaw]");
  return {v.x(), v.y(), normalizeAngle(v.z())};
}

Eigen::MatrixXd Reader::covariance(const YAML::Node& n, const std::string& path,
                                   std::initializer_list<int> allowed) const {
  const auto rows = sequence(n, path);
  const std::size_t r = rows.size();
  std::vector<std::vector<YAML::Node>> cells;
  for (std::size_t i = 0; i < r; ++i) {
    cells.push_back(sequence(rows[i], at(path, i)));
    if (cells[i].size() != cells[0].size())
      fail(at(path, i),
           "row has " + std::to_string(cells[i].size()) + " entries, row 0 has " + std::to_string(cells[0].size()),
           rows[i]);
  }
  const std::size_t c = r == 0 ? 0 : cells[0].size();
  bool sizeOk = false;
  std::string sizes;
  for (int k : allowed) {
    sizeOk = sizeOk || (r == static_cast<std::size_t>(k) && c == static_cast<std::size_t>(k));
    if (!sizes.empty()) sizes += " or ";
    sizes += std::to_string(k) + "x" + std::to_string(k);
  }
  if (!sizeOk) fail(path, "must be " + sizes + ", got " + std::to_string(r) + "x" + std::to_string(c), n);
  Eigen::MatrixXd m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  for (std::size_t i = 0; i < r; ++i)
    for (std::size_t j = 0; j < c; ++j)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = number(cells[i][j], at(at(path, i), j));
  try {
    checkCovariance(m, source_, path);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string(e.what()) + location(n));
  }
  return m;
}

std::vector<std::pair<std::string, YAML::Node>> Reader::namedEntries(const YAML::Node& n,
                                                                     const std::string& path) const {
  if (!n.IsMap()) fail(path, "expected a map, got " + describe(n), n);
  std::vector<std::pair<std::string, YAML::Node>> out;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar() || key.Scalar().empty()) fail(path, "names must be non-empty strings, got " + describe(key), key);
    const std::string& k = key.Scalar();
    for (const auto& e : out)
      if (e.first == k) fail(join(path, k), "duplicate name", key);
    out.emplace_back(k, it->second);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// MapView

MapView::MapView(const Reader& r, const YAML::Node& node, std::string path,
                 std::initializer_list<std::string_view> allowed)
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

std::optional<YAML::Node> MapView::get(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.first == key && !e.second.IsNull()) return e.second;
  return std::nullopt;
}

YAML::Node MapView::require(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.first == key) {
      if (e.second.IsNull()) reader_.fail(join(path_, key), "must not be empty", e.second);
      return e.second;
    }
  reader_.fail(join(path_, key), "missing field", node_);
}

}  // namespace arplace::io::yaml
