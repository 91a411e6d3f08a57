#include "arplace/place/scene.hpp"

#include "arplace/base/error.hpp"
#include "arplace/geometry/covariance.hpp"
#include "arplace/geometry/polygon.hpp"
#include "arplace/base/text.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

namespace arplace {
namespace {

std::string indexed(std::string_view list, std::size_t i) {
  return std::string(list) + "[" + std::to_string(i) + "]";
}

// Axis-aligned box accumulated from points.
struct Box {
  double xmin = std::numeric_limits<double>::infinity();
  double ymin = std::numeric_limits<double>::infinity();
  double xmax = -std::numeric_limits<double>::infinity();
  double ymax = -std::numeric_limits<double>::infinity();
  void add(const Vector2& p) {
    xmin = std::min(xmin, p.x());
    ymin = std::min(ymin, p.y());
    xmax = std::max(xmax, p.x());
    ymax = std::max(ymax, p.y());
  }
};

// The box sceneGridGeometry covers (before snapping to the lattice).
Box sceneBox(const Scene& scene, double margin) {
  Box box;
  if (scene.grid.bounds) {
    const auto& b = *scene.grid.bounds;
    box.add({b[0], b[1]});
    box.add({b[2], b[3]});
    return box;
  }
  box.add(scene.robot.pose.translation());
  for (const Particle& p : scene.robot.particles) box.add(p.position);
  for (const Table& t : scene.tables)
    for (const Vector2& v : t.worldOutline()) box.add(v);
  for (const Obstacle& o : scene.obstacles)
    if (o.length > 0.0 && o.width > 0.0)
      for (const Vector2& v : centredRectangle(o.length, o.width)) box.add(o.pose.transformPoint(v));
  box.xmin -= margin;
  box.ymin -= margin;
  box.xmax += margin;
  box.ymax += margin;
  if (scene.map && scene.map->cells) {
    const std::array<double, 4> m = mapExtent(*scene.map->cells);
    box.add({m[0], m[1]});
    box.add({m[2], m[3]});
  }
  return box;
}

void requireFinite(double v, std::string_view source, const std::string& field) {
  if (!std::isfinite(v)) throw InvalidInput(source, field, "not a finite number (" + shortestDecimal(v) + ")");
}

void requirePositive(double v, std::string_view source, const std::string& field) {
  requireFinite(v, source, field);
  if (!(v > 0.0)) throw InvalidInput(source, field, "must be > 0, got " + shortestDecimal(v));
}

using L = SceneLimits;

std::string number(double v) { return shortestDecimal(v); }

void requireInRange(double v, double lo, double hi, std::string_view source, const std::string& field,
                    std::string_view unit) {
  requireFinite(v, source, field);
  if (!(v >= lo && v <= hi))
    throw InvalidInput(source, field,
                       "must be in [" + number(lo) + ", " + number(hi) + "]" + std::string(unit) + ", got " + number(v));
}

void requireLength(double v, std::string_view source, const std::string& field) {
  requirePositive(v, source, field);
  if (!(v <= L::maxLength))
    throw InvalidInput(source, field, "must be at most " + number(L::maxLength) + " m, got " + number(v));
}

// A coordinate within +-limit [m] of `origin` (named in the message).
void requireWithin(double v, double limit, std::string_view origin, std::string_view source, const std::string& field) {
  requireFinite(v, source, field);
  if (!(std::abs(v) <= limit))
    throw InvalidInput(source, field,
                       "must be within +-" + number(limit) + " m of " + std::string(origin) + ", got " + number(v));
}

// |x|, |y| of a world position.
void requireCoordinate(double v, std::string_view source, const std::string& field) {
  requireWithin(v, L::maxCoordinate, "the world origin", source, field);
}

void requirePoint(const Vector2& p, std::string_view source, const std::string& field) {
  requireCoordinate(p.x(), source, field + "[0]");
  requireCoordinate(p.y(), source, field + "[1]");
}

void requirePose(const Pose2& p, std::string_view source, const std::string& field) {
  requirePoint(p.translation(), source, field);
  requireFinite(p.yaw, source, field + "[2]");
}

void requireCount(std::size_t count, std::size_t limit, std::string_view source, const std::string& field,
                  std::string_view what) {
  if (count > limit)
    throw InvalidInput(source, field,
                       std::to_string(count) + " " + std::string(what) + ", more than the limit of " +
                           std::to_string(limit));
}

void requireSigma(double sigma, double limit, std::string_view source, const std::string& field,
                  const std::string& limitText) {
  if (!(sigma <= limit))
    throw InvalidInput(source, field, "standard deviation " + number(sigma) + " is more than " + limitText);
}

// A position covariance that conditions a grid (robot, tables, obstacles): a kernel of at most
// maxSigmaCells standard deviations in cells.
void requireConvolvedSigma(const Matrix2& c, double resolution, std::string_view source, const std::string& field) {
  const double limit = L::maxSigmaCells * resolution;
  requireSigma(largestStandardDeviation(c), limit, source, field,
               number(L::maxSigmaCells) + " cells of " + number(resolution) + " m (" + number(limit) + " m)");
}

void requireYawSigma(const Matrix3& c, std::string_view source, const std::string& field) {
  requireSigma(std::sqrt(std::max(0.0, c(2, 2))), L::maxYawSigma, source, field + "[2][2]",
               number(L::maxYawSigma) + " rad");
}

void requireUnique(std::set<std::string>& seen, const std::string& name, std::string_view source,
                   const std::string& field) {
  if (name.empty()) throw InvalidInput(source, field, "must not be empty");
  if (!seen.insert(name).second) throw InvalidInput(source, field, "duplicate name '" + name + "'");
}

void requireVertex(double v, std::string_view source, const std::string& field) {
  requireWithin(v, L::maxLength, "the table's centre", source, field);
}

void validateOutline(const Table& t, std::string_view source, const std::string& field) {
  if (t.outline.size() < 3)
    throw InvalidInput(source, field,
                       "a table outline needs at least 3 vertices, got " + std::to_string(t.outline.size()));
  requireCount(t.outline.size(), L::maxTableVertices, source, field, "vertices");
  for (std::size_t i = 0; i < t.outline.size(); ++i) {
    requireVertex(t.outline[i].x(), source, indexed(field, i) + "[0]");
    requireVertex(t.outline[i].y(), source, indexed(field, i) + "[1]");
  }
  if (!isSimplePolygon(t.outline))
    throw InvalidInput(source, field, "not a simple polygon (edges cross or touch, or repeated vertices)");
  const double area = signedArea(t.outline);
  if (!(area > 0.0))
    throw InvalidInput(source, field,
                       "vertices are clockwise (signed area " + shortestDecimal(area) + "); list them counter-clockwise");
}

}  // namespace

const Table* Scene::findTable(const std::string& name) const {
  for (const Table& t : tables)
    if (t.name == name) return &t;
  return nullptr;
}

const SceneObject* Scene::findObject(const std::string& name) const {
  for (const SceneObject& o : objects)
    if (o.name == name) return &o;
  return nullptr;
}

GridGeometry sceneGridGeometry(const Scene& scene, double margin) {
  ARPLACE_REQUIRE(std::isfinite(margin) && margin >= 0.0, "grid margin must be finite and non-negative");
  const Box box = sceneBox(scene, margin);
  return GridGeometry::covering(box.xmin, box.ymin, box.xmax, box.ymax, scene.grid.resolution);
}

void validateScene(const Scene& scene, std::string_view source) {
  if (scene.version != 1)
    throw InvalidInput(source, "version", "unsupported version " + std::to_string(scene.version) + " (expected 1)");

  // counts first: they bound the work of every check below
  requireCount(scene.tables.size(), L::maxTables, source, "tables", "tables");
  requireCount(scene.obstacles.size(), L::maxObstacles, source, "obstacles", "obstacles");
  requireCount(scene.objects.size(), L::maxObjects, source, "objects", "objects");
  requireCount(scene.robot.particles.size(), L::maxParticles, source, "robot.particles", "particles");
  requireCount(scene.failures.size(), L::maxFailures, source, "failures", "failures");

  // grid
  const double res = scene.grid.resolution;
  requireInRange(res, L::minResolution, L::maxResolution, source, "grid.resolution", " m");
  if (scene.grid.bounds) {
    const auto& b = *scene.grid.bounds;
    for (std::size_t i = 0; i < 4; ++i) requireCoordinate(b[i], source, indexed("grid.bounds", i));
    if (!(b[0] < b[2])) throw InvalidInput(source, "grid.bounds", "xmin " + shortestDecimal(b[0]) + " must be < xmax " + shortestDecimal(b[2]));
    if (!(b[1] < b[3])) throw InvalidInput(source, "grid.bounds", "ymin " + shortestDecimal(b[1]) + " must be < ymax " + shortestDecimal(b[3]));
  }

  // samples
  if (scene.samples.objectSamples < 1 || scene.samples.objectSamples > L::maxObjectSamples)
    throw InvalidInput(source, "samples.object",
                       "must be an integer in [1, " + std::to_string(L::maxObjectSamples) + "], got " +
                           std::to_string(scene.samples.objectSamples));

  // robot
  requirePose(scene.robot.pose, source, "robot.pose");
  checkCovariance(scene.robot.covariance, source, "robot.covariance");
  requireConvolvedSigma(scene.robot.covariance.topLeftCorner<2, 2>(), res, source, "robot.covariance");
  requireYawSigma(scene.robot.covariance, source, "robot.covariance");
  if (!scene.robot.particles.empty()) {
    if (!scene.robot.covariance.isZero(0.0))
      throw InvalidInput(source, "robot", "give either particles or a covariance, not both");
    double total = 0.0;
    const double reach = L::maxParticleCells * res;
    for (std::size_t i = 0; i < scene.robot.particles.size(); ++i) {
      const Particle& p = scene.robot.particles[i];
      const std::string f = indexed("robot.particles", i);
      requirePoint(p.position, source, f);
      requireFinite(p.weight, source, f + "[2]");
      if (p.weight < 0.0) throw InvalidInput(source, f + "[2]", "weight must be >= 0, got " + shortestDecimal(p.weight));
      const double away = (p.position - scene.robot.pose.translation()).cwiseAbs().maxCoeff();
      if (!(away <= reach))
        throw InvalidInput(source, f,
                           "is " + number(away) + " m from the robot's mean pose, more than " +
                               number(L::maxParticleCells) + " cells of " + number(res) + " m (" + number(reach) + " m)");
      total += p.weight;
    }
    if (!(total > 0.0) || !std::isfinite(total))
      throw InvalidInput(source, "robot.particles", "weights must have a positive, finite sum, got " + shortestDecimal(total));
  }

  // tables
  std::set<std::string> names;
  for (std::size_t i = 0; i < scene.tables.size(); ++i) {
    const Table& t = scene.tables[i];
    const std::string f = indexed("tables", i);
    requireUnique(names, t.name, source, f + ".name");
    requirePose(t.pose, source, f + ".pose");
    validateOutline(t, source, f + ".polygon");
    requirePositive(t.height, source, f + ".height");
    if (!(t.height <= L::maxHeight))
      throw InvalidInput(source, f + ".height", "must be at most " + number(L::maxHeight) + " m, got " + number(t.height));
    if (t.covariance) {
      checkCovariance(*t.covariance, source, f + ".covariance");
      requireConvolvedSigma(*t.covariance, res, source, f + ".covariance");
    }
  }

  // obstacles
  names.clear();
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    const std::string f = indexed("obstacles", i);
    requireUnique(names, o.name, source, f + ".name");
    requirePose(o.pose, source, f + ".pose");
    requireLength(o.length, source, f + ".size[0]");
    requireLength(o.width, source, f + ".size[1]");
    if (o.covariance) {
      checkCovariance(*o.covariance, source, f + ".covariance");
      requireConvolvedSigma(*o.covariance, res, source, f + ".covariance");
    }
  }

  // objects
  names.clear();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string f = indexed("objects", i);
    requireUnique(names, o.name, source, f + ".name");
    const Table* table = scene.findTable(o.table);
    if (table == nullptr) throw InvalidInput(source, f + ".on", "unknown table '" + o.table + "'");
    requirePoint(o.position, source, f + ".pose");
    if (o.yaw) requireFinite(*o.yaw, source, f + ".pose[2]");
    checkCovariance(o.covariance, source, f + ".covariance");
    requireSigma(largestStandardDeviation(o.covariance.topLeftCorner<2, 2>()), L::maxObjectSigma, source,
                 f + ".covariance", number(L::maxObjectSigma) + " m");
    requireYawSigma(o.covariance, source, f + ".covariance");
    if (!containsPoint(table->worldOutline(), o.position))
      throw InvalidInput(source, f + ".pose",
                         "(" + shortestDecimal(o.position.x()) + ", " + shortestDecimal(o.position.y()) + ") is not on table '" + o.table +
                             "'");
    if (o.types.empty()) throw InvalidInput(source, f + ".types", "must name at least one type");
    requireCount(o.types.size(), L::maxTypes, source, f + ".types", "types");
    std::set<std::string> typeNames;
    double total = 0.0;
    for (const auto& [type, p] : o.types) {
      const std::string tf = f + ".types." + type;
      if (type.empty()) throw InvalidInput(source, f + ".types", "type names must not be empty");
      if (!typeNames.insert(type).second) throw InvalidInput(source, tf, "duplicate type");
      requireFinite(p, source, tf);
      if (p < 0.0 || p > 1.0) throw InvalidInput(source, tf, "probability must be in [0, 1], got " + shortestDecimal(p));
      total += p;
    }
    if (std::abs(total - 1.0) > 1e-6)
      throw InvalidInput(source, f + ".types", "probabilities must sum to 1, they sum to " + shortestDecimal(total));
  }

  // failures, task, models, put_down
  for (std::size_t i = 0; i < scene.failures.size(); ++i) requirePoint(scene.failures[i], source, indexed("failures", i));
  if (scene.task.arms.empty()) throw InvalidInput(source, "task.arms", "must name at least one arm");
  for (std::size_t i = 0; i < scene.task.arms.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (scene.task.arms[i] == scene.task.arms[j])
        throw InvalidInput(source, indexed("task.arms", i),
                           "duplicate arm '" + std::string(toString(scene.task.arms[i])) + "'");
  const std::pair<const char*, double> weights[] = {
      {"task.w_success", scene.task.wSuccess}, {"task.w_time", scene.task.wTime}, {"task.w_energy", scene.task.wEnergy}};
  for (const auto& [field, w] : weights) requireInRange(w, 0.0, L::maxWeight, source, field, "");
  requireInRange(scene.task.manipulationSeconds, 0.0, L::maxManipulationSeconds, source, "task.manipulation_s", " s");
  requireInRange(scene.task.twoObjectThreshold, 0.0, 1.0, source, "task.two_object_threshold", "");
  if (scene.models.empty()) throw InvalidInput(source, "models", "must not be empty");
  if (scene.putDown) requirePose(*scene.putDown, source, "put_down");
  if (scene.map) {
    if (scene.map->file.empty()) throw InvalidInput(source, "map.file", "must not be empty");
    if (scene.map->cells) validateOccupancyMap(*scene.map->cells, scene.map->file);
  }

  // The grid this scene asks for must be of a sane size.
  const Box box = sceneBox(scene, 1.2);
  const double cells = std::ceil((box.xmax - box.xmin) / res + 1.0) * std::ceil((box.ymax - box.ymin) / res + 1.0);
  if (!(cells <= kMaxSceneGridCells))
    throw InvalidInput(source, scene.grid.bounds ? "grid.bounds" : "grid",
                       "the scene's grid would have about " + shortestDecimal(cells) + " cells at resolution " + shortestDecimal(res) +
                           " m, more than " + shortestDecimal(kMaxSceneGridCells) +
                           (scene.map && !scene.grid.bounds
                                ? " (the grid covers the map: give grid.bounds, or a coarser resolution)"
                                : " (check bounds, resolution and coordinates)"));
}

}  // namespace arplace
