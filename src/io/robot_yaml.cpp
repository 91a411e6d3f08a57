#include "arplace/io/robot_yaml.hpp"

#include "arplace/error.hpp"
#include "arplace/io/atomic_file.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace arplace::io {
namespace {

// Strict reading in the style of src/io/scene_yaml.cpp: known fields only, numbers as numbers,
// every error names the source, the dotted field path and the value.

enum class NumberParse { Ok, NotANumber, OutOfRange };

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

std::string quoteForMessage(const std::string& s) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c < 0x20 || c == 0x7f) ? '?' : s[i];
  }
  if (s.size() > kMax) out += "...";
  return out + "'";
}

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return quoteForMessage(n.Scalar());
    case YAML::NodeType::Sequence: return "a sequence of " + std::to_string(n.size()) + " entries";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

std::string location(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  if (m.is_null()) return "";
  return " (line " + std::to_string(m.line + 1) + ", column " + std::to_string(m.column + 1) + ")";
}

std::string join(std::string_view path, std::string_view key) {
  if (path.empty()) return std::string(key);
  return std::string(path) + "." + std::string(key);
}

std::string at(std::string_view path, std::size_t i) { return std::string(path) + "[" + std::to_string(i) + "]"; }

class Reader {
 public:
  explicit Reader(std::string_view source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem, const YAML::Node& node) const {
    throw InvalidInput(source_, field, problem + location(node));
  }

  double number(const YAML::Node& n, const std::string& path) const {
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

  double positive(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (!(v > 0.0)) fail(path, "must be > 0, got " + describe(n), n);
    return v;
  }

  double nonNegative(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (v < 0.0) fail(path, "must be >= 0, got " + describe(n), n);
    return v;
  }

  std::int64_t integer(const YAML::Node& n, const std::string& path) const {
    const double v = number(n, path);
    if (v != std::floor(v) || std::abs(v) > 1e9) fail(path, "expected an integer, got " + describe(n), n);
    return static_cast<std::int64_t>(v);
  }

  std::string string(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a string, got " + describe(n), n);
    return n.Scalar();
  }

  std::string name(const YAML::Node& n, const std::string& path) const {
    std::string s = string(n, path);
    if (s.empty()) fail(path, "must not be empty", n);
    return s;
  }

  std::vector<YAML::Node> sequence(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) fail(path, "expected a sequence, got " + describe(n), n);
    std::vector<YAML::Node> out;
    out.reserve(n.size());
    for (const YAML::Node& e : n) out.push_back(e);
    return out;
  }

  Eigen::Vector3d triple(const YAML::Node& n, const std::string& path, const char* what) const {
    const auto s = sequence(n, path);
    if (s.size() != 3)
      fail(path, std::string("expected ") + what + " (3 numbers), got " + std::to_string(s.size()) + " entries", n);
    return {number(s[0], at(path, 0)), number(s[1], at(path, 1)), number(s[2], at(path, 2))};
  }

 private:
  static bool plainOrNumericTag(const YAML::Node& n) {
    const std::string& tag = n.Tag();
    return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
  }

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
      if (e.first == key) {
        if (e.second.IsNull()) reader_.fail(join(path_, key), "must not be empty", e.second);
        return e.second;
      }
    reader_.fail(join(path_, key), "missing field", node_);
  }

  std::string path(std::string_view key) const { return join(path_, key); }

 private:
  const Reader& reader_;
  YAML::Node node_;
  std::string path_;
  std::vector<std::pair<std::string, YAML::Node>> entries_;
};

constexpr double kDeg = kPi / 180.0;

// Fixed-axis roll, pitch, yaw (URDF convention): R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rpyMatrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// An angle given either as `<key>` [rad] or `<key>_deg` [deg] (exactly one of them).
std::optional<double> angle(const Reader& r, const MapView& m, const std::string& key, const YAML::Node& node) {
  const auto rad = m.get(key);
  const auto deg = m.get(key + "_deg");
  if (rad && deg) r.fail(m.path(key), "give either " + key + " [rad] or " + key + "_deg [deg], not both", *deg);
  if (rad) return r.number(*rad, m.path(key));
  if (deg) return r.number(*deg, m.path(key + "_deg")) * kDeg;
  (void)node;
  return std::nullopt;
}

double requireAngle(const Reader& r, const MapView& m, const std::string& key, const YAML::Node& node) {
  const auto v = angle(r, m, key, node);
  if (!v) r.fail(m.path(key + "_deg"), "missing field (or " + key + " in radians)", node);
  return *v;
}

DhJoint parseJoint(const Reader& r, const YAML::Node& n, const std::string& path) {
  const MapView m(r, n, path, {"theta", "theta_deg", "d", "a", "alpha", "alpha_deg", "min", "min_deg", "max", "max_deg"});
  DhJoint j;
  j.home = requireAngle(r, m, "theta", n);
  j.d = r.number(m.require("d"), m.path("d"));
  j.a = r.number(m.require("a"), m.path("a"));
  j.alpha = requireAngle(r, m, "alpha", n);
  j.minAngle = requireAngle(r, m, "min", n);
  j.maxAngle = requireAngle(r, m, "max", n);
  const double lim = 2.0 * kPi + 1e-9;
  if (std::abs(j.home) > lim) r.fail(m.path("theta_deg"), "home angle must be within +-360 deg", n);
  if (std::abs(j.alpha) > lim) r.fail(m.path("alpha_deg"), "alpha must be within +-360 deg", n);
  if (!(j.minAngle <= 0.0) || j.minAngle < -lim)
    r.fail(m.path("min_deg"), "joint minimum must be in [-360, 0] deg (home lies within the limits), got " +
                                  std::to_string(j.minAngle / kDeg) + " deg",
           n);
  if (!(j.maxAngle >= 0.0) || j.maxAngle > lim)
    r.fail(m.path("max_deg"), "joint maximum must be in [0, 360] deg (home lies within the limits), got " +
                                  std::to_string(j.maxAngle / kDeg) + " deg",
           n);
  if (!(j.maxAngle > j.minAngle)) r.fail(m.path("max_deg"), "joint maximum must exceed the minimum", n);
  return j;
}

GripperDescription parseGripper(const Reader& r, const YAML::Node& n, const std::string& path) {
  const MapView m(r, n, path, {"tool_offset", "max_opening", "finger_length", "finger_width", "max_force"});
  GripperDescription g;
  if (auto v = m.get("tool_offset")) g.toolOffset = r.nonNegative(*v, m.path("tool_offset"));
  if (auto v = m.get("max_opening")) g.maxOpening = r.positive(*v, m.path("max_opening"));
  if (auto v = m.get("finger_length")) g.fingerLength = r.positive(*v, m.path("finger_length"));
  if (auto v = m.get("finger_width")) g.fingerWidth = r.positive(*v, m.path("finger_width"));
  if (auto v = m.get("max_force")) g.maxForce = r.positive(*v, m.path("max_force"));
  if (g.maxOpening > 0.5) r.fail(m.path("max_opening"), "must be at most 0.5 m", n);
  return g;
}

Eigen::Isometry3d parseMount(const Reader& r, const YAML::Node& n, const std::string& path) {
  const MapView m(r, n, path, {"xyz", "rpy", "rpy_deg"});
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = r.triple(m.require("xyz"), m.path("xyz"), "[x, y, z]");
  const auto rad = m.get("rpy");
  const auto deg = m.get("rpy_deg");
  if (rad && deg) r.fail(m.path("rpy"), "give either rpy [rad] or rpy_deg [deg], not both", *deg);
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
  if (rad) rpy = r.triple(*rad, m.path("rpy"), "[roll, pitch, yaw]");
  if (deg) rpy = r.triple(*deg, m.path("rpy_deg"), "[roll, pitch, yaw]") * kDeg;
  t.linear() = rpyMatrix(rpy);
  return t;
}

ArmDescription parseArm(const Reader& r, const YAML::Node& n, const std::string& path) {
  const MapView m(r, n, path, {"name", "side", "mount", "joints", "gripper"});
  ArmDescription arm;
  arm.name = r.name(m.require("name"), m.path("name"));
  const YAML::Node sideNode = m.require("side");
  const auto side = armFromString(r.string(sideNode, m.path("side")));
  if (!side) r.fail(m.path("side"), "must be 'right' or 'left', got " + describe(sideNode), sideNode);
  arm.side = *side;
  arm.mount = parseMount(r, m.require("mount"), m.path("mount"));
  const auto joints = r.sequence(m.require("joints"), m.path("joints"));
  if (joints.empty() || joints.size() > 12)
    r.fail(m.path("joints"), "expected 1 to 12 joints, got " + std::to_string(joints.size()), m.require("joints"));
  for (std::size_t i = 0; i < joints.size(); ++i) arm.joints.push_back(parseJoint(r, joints[i], at(m.path("joints"), i)));
  if (auto g = m.get("gripper")) arm.gripper = parseGripper(r, *g, m.path("gripper"));
  return arm;
}

RobotDescription parseRoot(const Reader& r, const YAML::Node& root) {
  const MapView m(r, root, "", {"version", "name", "base", "drive", "arms"});
  const YAML::Node version = m.require("version");
  if (r.integer(version, "version") != 1) r.fail("version", "unsupported version " + describe(version) + " (expected 1)", version);
  RobotDescription robot;
  robot.name = r.name(m.require("name"), "name");
  {
    const YAML::Node b = m.require("base");
    const MapView bm(r, b, "base", {"radius", "height", "overhang_radius"});
    robot.baseRadius = r.positive(bm.require("radius"), bm.path("radius"));
    robot.baseHeight = r.positive(bm.require("height"), bm.path("height"));
    robot.overhangRadius = robot.baseRadius;
    if (auto v = bm.get("overhang_radius")) {
      robot.overhangRadius = r.positive(*v, bm.path("overhang_radius"));
      if (robot.overhangRadius < robot.baseRadius)
        r.fail(bm.path("overhang_radius"), "must be >= base.radius", *v);
    }
    if (robot.baseRadius > 5.0) r.fail(bm.path("radius"), "must be at most 5 m", b);
  }
  if (auto d = m.get("drive")) {
    const MapView dm(r, *d, "drive", {"max_linear_speed", "max_angular_speed", "max_angular_speed_deg"});
    if (auto v = dm.get("max_linear_speed")) robot.drive.maxLinearSpeed = r.positive(*v, dm.path("max_linear_speed"));
    if (auto w = angle(r, dm, "max_angular_speed", *d)) {
      if (!(*w > 0.0)) r.fail(dm.path("max_angular_speed"), "must be > 0", *d);
      robot.drive.maxAngularSpeed = *w;
    }
  }
  const YAML::Node armsNode = m.require("arms");
  const auto arms = r.sequence(armsNode, "arms");
  if (arms.empty() || arms.size() > 2) r.fail("arms", "expected one or two arms, got " + std::to_string(arms.size()), armsNode);
  for (std::size_t i = 0; i < arms.size(); ++i) {
    ArmDescription a = parseArm(r, arms[i], at("arms", i));
    for (const ArmDescription& other : robot.arms) {
      if (other.side == a.side) r.fail(at("arms", i) + ".side", "two arms on the " + std::string(toString(a.side)) + " side", arms[i]);
      if (other.name == a.name) r.fail(at("arms", i) + ".name", "duplicate arm name '" + a.name + "'", arms[i]);
    }
    robot.arms.push_back(std::move(a));
  }
  return robot;
}

// yaml-cpp's LoadAll can loop forever on some inputs: count documents with a capped event pass.
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

YAML::Node loadSingleDocument(const std::string& text, std::string_view source) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    int documents = 0;
    while (documents < 2 && parser.HandleNextDocument(counter)) ++documents;
    if (documents == 0) throw InvalidInput(source, "", "empty document (expected a robot map)");
    if (documents > 1) throw InvalidInput(source, "", "expected one YAML document, found more");
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    std::string where;
    if (!e.mark.is_null())
      where = " at line " + std::to_string(e.mark.line + 1) + ", column " + std::to_string(e.mark.column + 1);
    throw InvalidInput(source, "", "not valid YAML" + where + ": " + e.msg);
  }
}

}  // namespace

RobotDescription parseRobot(std::string_view yaml, std::string_view source) {
  const Reader reader(source);
  try {
    return parseRoot(reader, loadSingleDocument(std::string(yaml), source));
  } catch (const YAML::Exception& e) {
    throw InvalidInput(source, "", std::string("malformed YAML: ") + e.what());
  }
}

RobotDescription loadRobot(const std::filesystem::path& path) { return parseRobot(readFile(path), path.string()); }

}  // namespace arplace::io
