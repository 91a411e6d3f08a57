#include "arplace/io/scene_yaml.hpp"

#include "arplace/base/error.hpp"
#include "arplace/geometry/detection.hpp"
#include "arplace/geometry/polygon.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/ros_map.hpp"
#include "arplace/io/strict_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace arplace::io {
namespace {

using namespace yaml;
using L = SceneLimits;

// A number in [lo, hi] (`unit` follows the range in the message: " m").
double inRange(const Reader& r, const YAML::Node& n, const std::string& path, double lo, double hi,
               const char* unit = "") {
  const double v = r.number(n, path);
  if (!(v >= lo && v <= hi))
    r.fail(path, "must be in [" + formatNumber(lo) + ", " + formatNumber(hi) + "]" + unit + ", got " + describe(n), n);
  return v;
}

// The entries of a list of at most `limit` entries, checked before any of them is read.
std::vector<YAML::Node> boundedSequence(const Reader& r, const YAML::Node& n, const std::string& path,
                                        std::size_t limit, const char* what) {
  if (n.IsSequence() && n.size() > limit)
    r.fail(path, std::to_string(n.size()) + " " + what + ", more than the limit of " + std::to_string(limit), n);
  return r.sequence(n, path);
}

// ---------------------------------------------------------------------------------------------
// Reading

void parseGrid(const Reader& r, const YAML::Node& n, GridSpec& grid) {
  const MapView m(r, n, "grid", {"resolution", "bounds"});
  if (auto v = m.get("resolution")) {
    grid.resolution = inRange(r, *v, m.path("resolution"), L::minResolution, L::maxResolution, " m");
  }
  if (auto v = m.get("bounds")) {
    const std::string p = m.path("bounds");
    const auto s = r.sequence(*v, p, 4, "[xmin, ymin, xmax, ymax]");
    std::array<double, 4> b{};
    for (std::size_t i = 0; i < 4; ++i) b[i] = r.number(s[i], at(p, i));
    if (!(b[0] < b[2])) r.fail(p, "xmin " + formatNumber(b[0]) + " must be < xmax " + formatNumber(b[2]), *v);
    if (!(b[1] < b[3])) r.fail(p, "ymin " + formatNumber(b[1]) + " must be < ymax " + formatNumber(b[3]), *v);
    grid.bounds = b;
  }
}

void parseSamples(const Reader& r, const YAML::Node& n, SamplingSpec& samples) {
  const MapView m(r, n, "samples", {"object", "seed"});
  if (auto v = m.get("object")) samples.objectSamples = static_cast<int>(r.integer(*v, m.path("object"), 1, L::maxObjectSamples));
  if (auto v = m.get("seed")) samples.seed = r.unsignedInteger(*v, m.path("seed"));
}

void parseRobot(const Reader& r, const YAML::Node& n, RobotEstimate& robot) {
  const MapView m(r, n, "robot", {"pose", "covariance", "particles"});
  robot.pose = r.pose(m.require("pose"), m.path("pose"));
  if (m.has("covariance") && m.has("particles"))
    r.fail("robot", "give either covariance or particles, not both", n);
  robot.covariance = Matrix3::Zero();
  if (auto v = m.get("covariance")) {
    const Eigen::MatrixXd c = r.covariance(*v, m.path("covariance"), {2, 3});
    robot.covariance.topLeftCorner(c.rows(), c.cols()) = c;
  }
  if (auto v = m.get("particles")) {
    const std::string p = m.path("particles");
    const auto s = boundedSequence(r, *v, p, L::maxParticles, "particles");
    if (s.empty()) r.fail(p, "must list at least one particle [x, y, weight]", *v);
    double total = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::string pi = at(p, i);
      const auto e = r.sequence(s[i], pi, 3, "[x, y, weight]");
      Particle particle;
      particle.position = {r.number(e[0], at(pi, 0)), r.number(e[1], at(pi, 1))};
      particle.weight = r.nonNegative(e[2], at(pi, 2));
      total += particle.weight;
      robot.particles.push_back(particle);
    }
    if (!(total > 0.0) || !std::isfinite(total))
      r.fail(p, "weights must have a positive, finite sum, got " + formatNumber(total), *v);
  }
}

Table parseTable(const Reader& r, const YAML::Node& n, const std::string& path) {
  const MapView m(r, n, path, {"name", "pose", "size", "polygon", "round", "height", "covariance"});
  const std::string name = r.name(m.require("name"), m.path("name"));
  const Pose2 pose = r.pose(m.require("pose"), m.path("pose"));
  const int shapes = int(m.has("size")) + int(m.has("polygon")) + int(m.has("round"));
  if (shapes == 0) r.fail(path, "needs one of size, polygon or round", n);
  if (shapes > 1) r.fail(path, "give only one of size, polygon and round", n);
  Table table;
  if (const auto sizeNode = m.get("size")) {
    const YAML::Node& v = *sizeNode;
    const std::string p = m.path("size");
    const auto s = r.sequence(v, p, 2, "[length, width]");
    const double length = r.positive(s[0], at(p, 0));
    const double width = r.positive(s[1], at(p, 1));
    table = Table::rectangle(name, pose, length, width);
  } else if (const auto polygonNode = m.get("polygon")) {
    const YAML::Node& v = *polygonNode;
    const std::string p = m.path("polygon");
    const auto s = boundedSequence(r, v, p, L::maxTableVertices, "vertices");
    if (s.size() < 3) r.fail(p, "a polygon needs at least 3 vertices, got " + std::to_string(s.size()), v);
    Polygon outline;
    for (std::size_t i = 0; i < s.size(); ++i) outline.push_back(r.point(s[i], at(p, i)));
    if (!isSimplePolygon(outline))
      r.fail(p, "not a simple polygon (edges cross or touch, or repeated vertices)", v);
    const double area = signedArea(outline);
    if (!(area > 0.0))
      r.fail(p, "vertices are clockwise (signed area " + formatNumber(area) + "); list them counter-clockwise", v);
    table.name = name;
    table.pose = pose;
    table.outline = std::move(outline);
  } else if (const auto roundNode = m.get("round")) {
    const YAML::Node& v = *roundNode;
    const MapView rm(r, v, m.path("round"), {"radius", "sides"});
    const double radius = r.positive(rm.require("radius"), rm.path("radius"));
    const int sides = static_cast<int>(r.integer(rm.require("sides"), rm.path("sides"), 3, static_cast<std::int64_t>(L::maxTableVertices)));
    table = Table::round(name, pose, radius, sides);
  }
  if (auto v = m.get("height")) table.height = r.positive(*v, m.path("height"));
  if (auto v = m.get("covariance")) table.covariance = Matrix2(r.covariance(*v, m.path("covariance"), {2}));
  return table;
}

Obstacle parseObstacle(const Reader& r, const YAML::Node& n, const std::string& path) {
  const MapView m(r, n, path, {"name", "pose", "size", "covariance"});
  Obstacle o;
  o.name = r.name(m.require("name"), m.path("name"));
  o.pose = r.pose(m.require("pose"), m.path("pose"));
  const std::string p = m.path("size");
  const auto s = r.sequence(m.require("size"), p, 2, "[length, width]");
  o.length = r.positive(s[0], at(p, 0));
  o.width = r.positive(s[1], at(p, 1));
  if (auto v = m.get("covariance")) o.covariance = Matrix2(r.covariance(*v, m.path("covariance"), {2}));
  return o;
}

// Types are a map of arbitrary names to probabilities, kept in file order.
void parseTypes(const Reader& r, const YAML::Node& n, const std::string& path, SceneObject& o) {
  if (!n.IsMap()) r.fail(path, "expected a map of type: probability, got " + describe(n), n);
  if (n.size() == 0) r.fail(path, "must name at least one type", n);
  if (n.size() > L::maxTypes)
    r.fail(path, std::to_string(n.size()) + " types, more than the limit of " + std::to_string(L::maxTypes), n);
  double total = 0.0;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar() || key.Scalar().empty())
      r.fail(path, "type names must be non-empty strings, got " + describe(key), key);
    const std::string& type = key.Scalar();
    const std::string p = path + "." + type;
    for (const auto& e : o.types)
      if (e.first == type) r.fail(p, "duplicate type", key);
    const double prob = r.number(it->second, p);
    if (prob < 0.0 || prob > 1.0) r.fail(p, "probability must be in [0, 1], got " + describe(it->second), it->second);
    total += prob;
    o.types.emplace_back(type, prob);
  }
  if (std::abs(total - 1.0) > 1e-6) r.fail(path, "probabilities must sum to 1, they sum to " + formatNumber(total), n);
}

// Six numbers [x, y, z, roll, pitch, yaw]; a null yaw when `yawMayBeNull` (then *yawKnown = false).
Pose6 parsePose6(const Reader& r, const YAML::Node& n, const std::string& path, bool* yawKnown = nullptr) {
  const auto s = r.sequence(n, path, 6, yawKnown ? "[x, y, z, roll, pitch, yaw] (yaw may be null)"
                                                 : "[x, y, z, roll, pitch, yaw]");
  Pose6 p = Pose6::Zero();
  for (int i = 0; i < 6; ++i) {
    if (i == 5 && yawKnown) {
      *yawKnown = !s[5].IsNull();
      if (!*yawKnown) continue;
    }
    p(i) = r.number(s[static_cast<std::size_t>(i)], at(path, static_cast<std::size_t>(i)));
  }
  return p;
}

// camera: {pan_tilt: [x, y, z, roll, pitch, yaw], head: [...]}: R <- PT and PT head <- C.
PanTiltCamera parseCamera(const Reader& r, const YAML::Node& n) {
  if (!n.IsMap())
    r.fail("camera", "expected {pan_tilt: [x, y, z, roll, pitch, yaw], head: [...]}, got " + describe(n), n);
  const MapView m(r, n, "camera", {"pan_tilt", "head"});
  PanTiltCamera c;
  c.robotToPanTilt = toIsometry(parsePose6(r, m.require("pan_tilt"), m.path("pan_tilt")));
  c.headToCamera = toIsometry(parsePose6(r, m.require("head"), m.path("head")));
  return c;
}

// detection: {pose: C <- O, covariance: 6x6, pan_tilt: [pan, tilt]}, propagated to the world
// through the camera chain and the robot's estimate (geometry/detection.hpp).
void parseDetection(const Reader& r, const YAML::Node& n, const std::string& path,
                    const std::optional<PanTiltCamera>& camera, const RobotEstimate& robot, SceneObject& o) {
  if (!n.IsMap())
    r.fail(path,
           "expected {pose: [x, y, z, roll, pitch, yaw], covariance: 6x6, pan_tilt: [pan, tilt]}, got " + describe(n),
           n);
  if (!camera) r.fail(path, "a detection needs the scene's camera: {pan_tilt: [...], head: [...]}", n);
  const MapView m(r, n, path, {"pose", "covariance", "pan_tilt"});
  bool yawKnown = true;
  const Pose6 pose = parsePose6(r, m.require("pose"), m.path("pose"), &yawKnown);
  Matrix6 covariance = Matrix6::Zero();
  if (auto v = m.get("covariance")) covariance = r.covariance(*v, m.path("covariance"), {6});
  const auto pt = r.sequence(m.require("pan_tilt"), m.path("pan_tilt"), 2, "[pan, tilt]");
  const double pan = r.number(pt[0], at(m.path("pan_tilt"), 0));
  const double tilt = r.number(pt[1], at(m.path("pan_tilt"), 1));
  WorldDetection w;
  try {
    w = detectionToWorld(robot.pose, robot.covariance, camera->chainAt(pan, tilt), pose, covariance);
  } catch (const InvalidInput& e) {
    r.fail(path, e.what(), n);
  }
  const Pose2 planar = w.planarPose();
  o.position = planar.translation();
  if (yawKnown) o.yaw = normalizeAngle(planar.yaw);
  o.covariance = w.planarCovariance();
}

SceneObject parseObject(const Reader& r, const YAML::Node& n, const std::string& path,
                        const std::optional<PanTiltCamera>& camera, const RobotEstimate& robot) {
  const MapView m(r, n, path, {"name", "on", "pose", "covariance", "detection", "types"});
  SceneObject o;
  o.name = r.name(m.require("name"), m.path("name"));
  o.table = r.name(m.require("on"), m.path("on"));
  if (auto d = m.get("detection")) {
    if (m.has("pose") || m.has("covariance"))
      r.fail(path, "give either pose and covariance or a detection, not both", n);
    parseDetection(r, *d, m.path("detection"), camera, robot, o);
    parseTypes(r, m.require("types"), m.path("types"), o);
    return o;
  }
  {
    const std::string p = m.path("pose");
    const auto s = r.sequence(m.require("pose"), p, 3, "[x, y, yaw] (yaw may be null)");
    o.position = {r.number(s[0], at(p, 0)), r.number(s[1], at(p, 1))};
    if (!s[2].IsNull()) o.yaw = normalizeAngle(r.number(s[2], at(p, 2)));
  }
  o.covariance = Matrix3::Zero();
  if (auto v = m.get("covariance")) {
    const Eigen::MatrixXd c = r.covariance(*v, m.path("covariance"), {3, 2});
    o.covariance.topLeftCorner(c.rows(), c.cols()) = c;
  }
  parseTypes(r, m.require("types"), m.path("types"), o);
  return o;
}

void parseTask(const Reader& r, const YAML::Node& n, TaskWeights& task) {
  const MapView m(r, n, "task",
                  {"arms", "w_success", "w_time", "w_energy", "manipulation_s", "two_object_threshold"});
  if (auto v = m.get("arms")) {
    const std::string p = m.path("arms");
    const auto s = r.sequence(*v, p);
    if (s.empty()) r.fail(p, "must name at least one arm (right, left)", *v);
    task.arms.clear();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::string name = r.string(s[i], at(p, i));
      const std::optional<Arm> arm = armFromString(name);
      if (!arm) r.fail(at(p, i), "unknown arm " + describe(s[i]) + " (expected right or left)", s[i]);
      if (std::find(task.arms.begin(), task.arms.end(), *arm) != task.arms.end())
        r.fail(at(p, i), "duplicate arm " + describe(s[i]), s[i]);
      task.arms.push_back(*arm);
    }
  }
  if (auto v = m.get("w_success")) task.wSuccess = inRange(r, *v, m.path("w_success"), 0.0, L::maxWeight);
  if (auto v = m.get("w_time")) task.wTime = inRange(r, *v, m.path("w_time"), 0.0, L::maxWeight);
  if (auto v = m.get("w_energy")) task.wEnergy = inRange(r, *v, m.path("w_energy"), 0.0, L::maxWeight);
  // Plans for two objects (utility/plans.hpp): seconds per manipulation step, threshold of 5.6.3.3.
  if (auto v = m.get("manipulation_s")) task.manipulationSeconds = inRange(r, *v, m.path("manipulation_s"), 0.0, L::maxManipulationSeconds, " s");
  if (auto v = m.get("two_object_threshold")) {
    task.twoObjectThreshold = inRange(r, *v, m.path("two_object_threshold"), 0.0, 1.0);
  }
}

// map: {file: maps/office.yaml, unknown: occupied | free}; the cells are read by loadScene.
SceneMap parseMap(const Reader& r, const YAML::Node& n) {
  if (!n.IsMap()) r.fail("map", "expected {file: <map_server YAML>, unknown: occupied | free}, got " + describe(n), n);
  const MapView m(r, n, "map", {"file", "unknown"});
  SceneMap map;
  map.file = r.filePath(m.require("file"), m.path("file"));
  if (auto v = m.get("unknown")) {
    const std::string u = r.string(*v, m.path("unknown"));
    if (u == "occupied") {
      map.unknown = UnknownCells::Occupied;
    } else if (u == "free") {
      map.unknown = UnknownCells::Free;
    } else {
      r.fail(m.path("unknown"), "expected occupied or free, got " + describe(*v), *v);
    }
  }
  return map;
}

Scene parseSceneRoot(const Reader& r, const YAML::Node& root) {
  if (!root.IsMap()) r.fail("", "expected a map of scene fields at the top level, got " + describe(root), root);
  const MapView m(r, root, "",
                  {"version", "grid", "samples", "robot", "tables", "obstacles", "objects", "failures", "task",
                   "models", "put_down", "map", "camera"});
  Scene scene;
  r.version(m.require("version"));
  scene.version = 1;
  if (auto v = m.get("grid")) parseGrid(r, *v, scene.grid);
  if (auto v = m.get("samples")) parseSamples(r, *v, scene.samples);
  parseRobot(r, m.require("robot"), scene.robot);
  std::optional<PanTiltCamera> camera;
  if (auto v = m.get("camera")) camera = parseCamera(r, *v);
  if (auto v = m.get("tables")) {
    const auto s = boundedSequence(r, *v, "tables", L::maxTables, "tables");
    for (std::size_t i = 0; i < s.size(); ++i) scene.tables.push_back(parseTable(r, s[i], at("tables", i)));
  }
  if (auto v = m.get("obstacles")) {
    const auto s = boundedSequence(r, *v, "obstacles", L::maxObstacles, "obstacles");
    for (std::size_t i = 0; i < s.size(); ++i) scene.obstacles.push_back(parseObstacle(r, s[i], at("obstacles", i)));
  }
  if (auto v = m.get("objects")) {
    const auto s = boundedSequence(r, *v, "objects", L::maxObjects, "objects");
    for (std::size_t i = 0; i < s.size(); ++i) {
      const std::string p = at("objects", i);
      scene.objects.push_back(parseObject(r, s[i], p, camera, scene.robot));
    }
  }
  if (auto v = m.get("failures")) {
    const auto s = boundedSequence(r, *v, "failures", L::maxFailures, "failures");
    for (std::size_t i = 0; i < s.size(); ++i) scene.failures.push_back(r.point(s[i], at("failures", i)));
  }
  if (auto v = m.get("task")) parseTask(r, *v, scene.task);
  if (auto v = m.get("models")) scene.models = r.filePath(*v, "models");
  if (auto v = m.get("put_down")) scene.putDown = r.pose(*v, "put_down");
  if (auto v = m.get("map")) scene.map = parseMap(r, *v);
  return scene;
}

// ---------------------------------------------------------------------------------------------
// Writing

std::string formatList(std::initializer_list<double> values) {
  std::string out = "[";
  for (double v : values) out += (out.size() > 1 ? ", " : "") + formatNumber(v);
  return out + "]";
}

std::string formatPose(const Pose2& p) { return formatList({p.x, p.y, p.yaw}); }

std::string formatMatrix(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out += i > 0 ? ", [" : "[";
    for (Eigen::Index j = 0; j < m.cols(); ++j) out += (j > 0 ? ", " : "") + formatNumber(m(i, j));
    out += "]";
  }
  return out + "]";
}

// A 3x3 (x, y, yaw) covariance, written 2x2 when its yaw row and column are zero.
std::string formatCovariance3(const Matrix3& c) {
  const bool noYaw = c(2, 0) == 0.0 && c(2, 1) == 0.0 && c(2, 2) == 0.0 && c(0, 2) == 0.0 && c(1, 2) == 0.0;
  if (noYaw) return formatMatrix(c.topLeftCorner<2, 2>());
  return formatMatrix(c);
}

// The shortest shape spelling of a table outline that parses back to exactly the same vertices.
std::string formatTableShape(const Table& t) {
  const Polygon& o = t.outline;
  if (o.size() == 4) {
    const double length = 2.0 * o[1].x(), width = 2.0 * o[2].y();
    if (length > 0.0 && width > 0.0 && std::isfinite(length) && std::isfinite(width) &&
        centredRectangle(length, width) == o)
      return "size: " + formatList({length, width});
  }
  if (o.size() >= 3 && o.size() <= 1000) {
    const double r0 = o[0].norm();
    for (double r : {r0, std::nextafter(r0, 0.0), std::nextafter(r0, std::numeric_limits<double>::infinity())})
      if (r > 0.0 && std::isfinite(r) && regularPolygon(r, static_cast<int>(o.size())) == o)
        return "round: {radius: " + formatNumber(r) + ", sides: " + std::to_string(o.size()) + "}";
  }
  std::string out = "polygon: [";
  for (std::size_t i = 0; i < o.size(); ++i) out += (i > 0 ? ", " : "") + formatList({o[i].x(), o[i].y()});
  return out + "]";
}

}  // namespace

Scene parseScene(std::string_view yaml, std::string_view source) {
  Scene scene = parseDocument(yaml, source, "a scene map", parseSceneRoot);
  scene.source = std::string(source);
  validateScene(scene, source);
  return scene;
}

Scene loadScene(const std::filesystem::path& path) { return parseSceneAt(readFile(path), path); }

Scene parseSceneAt(std::string_view yaml, const std::filesystem::path& path) {
  Scene scene = parseScene(yaml, path.string());
  if (scene.map) {
    const std::filesystem::path file = mapFile(scene, path);
    try {
      scene.map->cells = std::make_shared<const OccupancyMap>(loadRosMap(file));
    } catch (const InvalidInput& e) {
      throw InvalidInput(path.string(), "map.file", e.what());
    }
    validateScene(scene, path.string());  // the grid now covers the map
  }
  return scene;
}

std::string sceneToYaml(const Scene& scene) {
  std::string y;
  y += "# ARPlace scene (docs/scene-format.md)\n";
  y += "version: " + std::to_string(scene.version) + "\n";
  y += "grid: {resolution: " + formatNumber(scene.grid.resolution);
  if (scene.grid.bounds) {
    const auto& b = *scene.grid.bounds;
    y += ", bounds: " + formatList({b[0], b[1], b[2], b[3]});
  }
  y += "}\n";
  y += "samples: {object: " + std::to_string(scene.samples.objectSamples) +
       ", seed: " + std::to_string(scene.samples.seed) + "}\n";

  y += "robot:\n  pose: " + formatPose(scene.robot.pose) + "\n";
  if (scene.robot.particles.empty()) {
    y += "  covariance: " + formatCovariance3(scene.robot.covariance) + "\n";
  } else {
    y += "  particles:\n";
    for (const Particle& p : scene.robot.particles)
      y += "    - " + formatList({p.position.x(), p.position.y(), p.weight}) + "\n";
  }

  y += scene.tables.empty() ? "tables: []\n" : "tables:\n";
  for (const Table& t : scene.tables) {
    y += "  - name: " + formatString(t.name) + "\n";
    y += "    pose: " + formatPose(t.pose) + "\n";
    y += "    " + formatTableShape(t) + "\n";
    y += "    height: " + formatNumber(t.height) + "\n";
    if (t.covariance) y += "    covariance: " + formatMatrix(*t.covariance) + "\n";
  }

  y += scene.obstacles.empty() ? "obstacles: []\n" : "obstacles:\n";
  for (const Obstacle& o : scene.obstacles) {
    y += "  - {name: " + formatString(o.name) + ", pose: " + formatPose(o.pose) +
         ", size: " + formatList({o.length, o.width});
    if (o.covariance) y += ", covariance: " + formatMatrix(*o.covariance);
    y += "}\n";
  }

  y += scene.objects.empty() ? "objects: []\n" : "objects:\n";
  for (const SceneObject& o : scene.objects) {
    y += "  - name: " + formatString(o.name) + "\n";
    y += "    on: " + formatString(o.table) + "\n";
    y += "    pose: [" + formatNumber(o.position.x()) + ", " + formatNumber(o.position.y()) + ", " +
         (o.yaw ? formatNumber(*o.yaw) : std::string("null")) + "]\n";
    y += "    covariance: " + formatCovariance3(o.covariance) + "\n";
    y += "    types: {";
    for (std::size_t i = 0; i < o.types.size(); ++i)
      y += (i > 0 ? ", " : "") + formatString(o.types[i].first) + ": " + formatNumber(o.types[i].second);
    y += "}\n";
  }

  y += "failures: [";
  for (std::size_t i = 0; i < scene.failures.size(); ++i)
    y += (i > 0 ? ", " : "") + formatList({scene.failures[i].x(), scene.failures[i].y()});
  y += "]\n";

  y += "task: {arms: [";
  for (std::size_t i = 0; i < scene.task.arms.size(); ++i)
    y += (i > 0 ? ", " : "") + std::string(toString(scene.task.arms[i]));
  y += "], w_success: " + formatNumber(scene.task.wSuccess) + ", w_time: " + formatNumber(scene.task.wTime) +
       ", w_energy: " + formatNumber(scene.task.wEnergy) +
       ", manipulation_s: " + formatNumber(scene.task.manipulationSeconds) +
       ", two_object_threshold: " + formatNumber(scene.task.twoObjectThreshold) + "}\n";
  y += "models: " + formatString(scene.models) + "\n";
  if (scene.putDown) y += "put_down: " + formatPose(*scene.putDown) + "\n";
  if (scene.map)
    y += "map: {file: " + formatString(scene.map->file) +
         ", unknown: " + (scene.map->unknown == UnknownCells::Occupied ? "occupied" : "free") + "}\n";
  return y;
}

std::filesystem::path mapFile(const Scene& scene, const std::filesystem::path& scenePath) {
  ARPLACE_REQUIRE(scene.map.has_value(), "the scene has no map");
  const std::filesystem::path file(scene.map->file);
  if (file.is_absolute()) return file;
  return scenePath.parent_path() / file;
}

std::filesystem::path modelsDirectory(const Scene& scene, const std::filesystem::path& scenePath) {
  const std::filesystem::path models(scene.models.empty() ? std::string("../models") : scene.models);
  if (models.is_absolute()) return models;
  return scenePath.parent_path() / models;
}

}  // namespace arplace::io
