#include "arplace/io/robot_yaml.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/strict_yaml.hpp"
#include "arplace/robot/chain.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

namespace arplace::io {
namespace {

// Strict reading (strict_yaml.hpp): known fields only, numbers as numbers, every error names the
// source, the dotted field path and the value.
using namespace yaml;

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

RobotDescription parseRobotRoot(const Reader& r, const YAML::Node& root) {
  const MapView m(r, root, "", {"version", "name", "base", "drive", "arms"});
  r.version(m.require("version"));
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

}  // namespace

RobotDescription parseRobot(std::string_view yaml, std::string_view source) {
  return parseDocument(yaml, source, "a robot map", parseRobotRoot);
}

RobotDescription loadRobot(const std::filesystem::path& path) { return parseRobot(readFile(path), path.string()); }

const ArmDescription& requireArm(const RobotDescription& robot, Arm side, std::string_view robotFile) {
  const ArmDescription* arm = robot.arm(side);
  if (arm == nullptr)
    throw InvalidInput(robotFile, "arms", "the robot has no " + std::string(toString(side)) + " arm");
  return *arm;
}

std::string robotInfoJson(const RobotDescription& robot) {
  nlohmann::json arms = nlohmann::json::array();
  for (const ArmDescription& arm : robot.arms) {
    const KinematicChain chain = chainFromDh(arm);
    nlohmann::json names = nlohmann::json::array(), limits = nlohmann::json::array();
    for (const ChainJoint& j : chain.joints) {
      names.push_back(j.name);
      limits.push_back(j.continuous ? nlohmann::json(nullptr) : nlohmann::json::array({j.lower, j.upper}));
    }
    arms.push_back({{"name", arm.name},
                    {"side", std::string(toString(arm.side))},
                    {"tip_link", chain.tipLink},
                    {"dof", chain.joints.size()},
                    {"joints", names},
                    {"limits", limits},
                    {"reach", chainReach(chain)}});
  }
  const nlohmann::json j = {{"name", robot.name},
                            {"base_link", "base_link"},
                            {"base", {{"radius", robot.baseRadius}, {"height", robot.baseHeight}}},
                            {"arms", arms}};
  return j.dump(2) + "\n";
}

}  // namespace arplace::io
