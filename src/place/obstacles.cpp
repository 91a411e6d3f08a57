#include "arplace/place/obstacles.hpp"

#include "arplace/base/clock.hpp"
#include "arplace/base/error.hpp"
#include "arplace/geometry/covariance.hpp"
#include "arplace/grid/rasterize.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>

namespace arplace {
namespace {

// Kernel radius [cells] along one axis, as gaussianKernel computes it.
int kernelReach(double variance, double resolution, double sigmas) {
  if (!(variance > 0.0)) return 0;
  return static_cast<int>(std::ceil(sigmas * std::sqrt(variance) / resolution));
}

}  // namespace

std::vector<ObstacleShape> sceneObstacleShapes(const Scene& scene) {
  std::vector<ObstacleShape> shapes;
  shapes.reserve(scene.tables.size() + scene.obstacles.size());
  for (std::size_t i = 0; i < scene.tables.size(); ++i) {
    const Table& t = scene.tables[i];
    ObstacleShape s;
    s.name = "tables[" + std::to_string(i) + "] " + t.name;
    s.outline = t.worldOutline();
    if (t.covariance) s.covariance = *t.covariance;
    shapes.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& o = scene.obstacles[i];
    ObstacleShape s;
    s.name = "obstacles[" + std::to_string(i) + "] " + o.name;
    for (const Vector2& v : centredRectangle(o.length, o.width)) s.outline.push_back(o.pose.transformPoint(v));
    if (o.covariance) s.covariance = *o.covariance;
    shapes.push_back(std::move(s));
  }
  return shapes;
}

Polygon circumscribedDisc(const Vector2& centre, double radius, int sides) {
  ARPLACE_REQUIRE(sides >= 3, "a disc polygon needs at least 3 sides");
  ARPLACE_REQUIRE(radius > 0.0 && std::isfinite(radius), "disc radius must be positive and finite");
  // Vertices at radius / cos(pi / n): the polygon's edges are tangent to the circle.
  const double rv = radius / std::cos(kPi / sides);
  Polygon p;
  p.reserve(static_cast<std::size_t>(sides));
  for (int k = 0; k < sides; ++k) {
    const double a = kPi / sides + 2.0 * kPi * k / sides;
    p.emplace_back(centre.x() + rv * std::cos(a), centre.y() + rv * std::sin(a));
  }
  return p;
}

void rasterizeGrownPolygon(std::span<const Vector2> outline, double radius, int discSides, Grid& grid, float value) {
  ARPLACE_REQUIRE(std::isfinite(radius) && radius >= 0.0, "growth radius must be finite and non-negative");
  ARPLACE_REQUIRE(discSides >= 3, "a disc polygon needs at least 3 sides");
  const std::size_t n = outline.size();
  if (n < 3) return;
  rasterizePolygon(outline, grid, value);
  if (radius == 0.0) return;
  // Orientation: the outward normal is to the right of each edge of a counter-clockwise polygon.
  const double orientation = signedArea(outline) >= 0.0 ? 1.0 : -1.0;
  std::array<Vector2, 4> quad;
  thread_local Polygon disc;  // reused: no allocation once warmed up
  disc.reserve(static_cast<std::size_t>(discSides));
  const double rv = radius / std::cos(kPi / discSides);
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2& a = outline[i];
    const Vector2& b = outline[(i + 1) % n];
    const Vector2 d = b - a;
    const double len = d.norm();
    if (len > 0.0) {
      const Vector2 outward = orientation * Vector2(d.y(), -d.x()) / len * radius;
      quad = {a, a + outward, b + outward, b};
      rasterizePolygon(quad, grid, value);
    }
    disc.clear();
    for (int k = 0; k < discSides; ++k) {
      const double t = kPi / discSides + 2.0 * kPi * k / discSides;
      disc.emplace_back(a.x() + rv * std::cos(t), a.y() + rv * std::sin(t));
    }
    rasterizePolygon(disc, grid, value);
  }
}

const Grid& ObstacleGrid::compute(std::span<const ObstacleShape> shapes, const GridGeometry& world,
                                  const ObstacleOptions& options, ObstacleTimings* timings,
                                  std::vector<Grid>* perShape) {
  ARPLACE_REQUIRE(std::isfinite(options.robotRadius) && options.robotRadius >= 0.0,
                  "robot radius must be finite and non-negative");
  ARPLACE_REQUIRE(options.truncateSigmas > 0.0, "truncateSigmas must be positive");
  const auto overallStart = Clock::now();
  ObstacleTimings t;
  occupancy_.reset(world, 0.0f);
  if (perShape) perShape->assign(shapes.size(), Grid(world, 0.0f));
  const double r = world.resolution;
  for (std::size_t si = 0; si < shapes.size(); ++si) {
    const ObstacleShape& shape = shapes[si];
    if (shape.outline.size() < 3) continue;
    const Matrix2& cov = shape.covariance;
    const bool uncertain = cov.cwiseAbs().maxCoeff() > 0.0 || !cov.allFinite();
    // 2x2: finite, symmetric, non-negative diagonal and determinant; else the full check throws.
    const bool plainPsd = cov.allFinite() && cov(0, 1) == cov(1, 0) && cov(0, 0) >= 0.0 && cov(1, 1) >= 0.0 &&
                          cov(0, 0) * cov(1, 1) - cov(0, 1) * cov(1, 0) >= 0.0;
    if (uncertain && !plainPsd) checkCovariance(cov, "scene", shape.name + ".covariance");
    // Local lattice: the grown shape's bounding box and the kernel's reach, clipped to the world
    // grown by that reach (cells further out cannot influence a world cell).
    const int kx = kernelReach(cov(0, 0), r, options.truncateSigmas);
    const int ky = kernelReach(cov(1, 1), r, options.truncateSigmas);
    double xmin = shape.outline[0].x(), xmax = xmin, ymin = shape.outline[0].y(), ymax = ymin;
    for (const Vector2& v : shape.outline) {
      ARPLACE_REQUIRE(v.allFinite(), "obstacle outline must be finite");
      xmin = std::min(xmin, v.x());
      xmax = std::max(xmax, v.x());
      ymin = std::min(ymin, v.y());
      ymax = std::max(ymax, v.y());
    }
    const double grow = options.robotRadius / std::cos(kPi / options.discSides) + r;
    const auto cellFloor = [r](double v, double o) { return static_cast<long>(std::floor((v - o) / r)); };
    long ix0 = cellFloor(xmin - grow, world.origin.x()) - kx, ix1 = cellFloor(xmax + grow, world.origin.x()) + 1 + kx;
    long iy0 = cellFloor(ymin - grow, world.origin.y()) - ky, iy1 = cellFloor(ymax + grow, world.origin.y()) + 1 + ky;
    ix0 = std::max<long>(ix0, -kx);
    iy0 = std::max<long>(iy0, -ky);
    ix1 = std::min<long>(ix1, world.width + kx);
    iy1 = std::min<long>(iy1, world.height + ky);
    if (ix1 <= ix0 || iy1 <= iy0) continue;
    GridGeometry local;
    local.resolution = r;
    local.origin = world.origin + Vector2(static_cast<double>(ix0) * r, static_cast<double>(iy0) * r);
    local.width = static_cast<int>(ix1 - ix0);
    local.height = static_cast<int>(iy1 - iy0);

    auto start = Clock::now();
    mask_.reset(local, 0.0f);
    rasterizeGrownPolygon(shape.outline, options.robotRadius, options.discSides, mask_, 1.0f);
    t.rasterize += msSince(start);

    const Grid* occupied = &mask_;
    if (uncertain) {
      start = Clock::now();
      try {
        gaussianKernelInto(kernel_, cov, r, options.truncateSigmas);
      } catch (const InvalidInput& e) {
        throw InvalidInput("scene", shape.name + ".covariance", e.what());
      }
      t.kernel += msSince(start);
      start = Clock::now();
      // The occupancy of c is P(c - e inside the shape), e ~ N(0, cov): a Gaussian is symmetric, so
      // this is the correlation convolve() computes.
      convolve(mask_, kernel_, blurred_, scratch_);
      occupied = &blurred_;
      t.condition += msSince(start);
    }

    start = Clock::now();
    const int wx0 = static_cast<int>(std::max<long>(ix0, 0)), wx1 = static_cast<int>(std::min<long>(ix1, world.width));
    const int wy0 = static_cast<int>(std::max<long>(iy0, 0)), wy1 = static_cast<int>(std::min<long>(iy1, world.height));
    for (int wy = wy0; wy < wy1; ++wy) {
      const int ly = static_cast<int>(wy - iy0);
      for (int wx = wx0; wx < wx1; ++wx) {
        const float v = occupied->at(static_cast<int>(wx - ix0), ly);
        if (v <= 0.0f) continue;
        float& acc = occupancy_.at(wx, wy);
        acc = std::min(1.0f, acc + std::min(1.0f, v));
        if (perShape) (*perShape)[si].at(wx, wy) = std::min(1.0f, v);
      }
    }
    t.merge += msSince(start);
  }
  t.overall = msSince(overallStart);
  if (timings) *timings = t;
  return occupancy_;
}

Grid mapOccupancy(const Scene& scene, const GridGeometry& world, double robotRadius) {
  if (!scene.map) return Grid(world, 0.0f);
  if (!scene.map->cells)
    throw InvalidInput(scene.source, "map",
                       "the map '" + scene.map->file + "' is not loaded (a scene read with loadScene loads it)");
  return growOccupancy(resampleOccupancy(*scene.map->cells, scene.map->unknown, world), robotRadius);
}

void addOccupancy(Grid& acc, const Grid& other) {
  ARPLACE_REQUIRE(acc.geometry() == other.geometry(), "occupancy grids must have the same cells");
  const std::span<float> a = acc.data();
  const std::span<const float> o = other.data();
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = std::min(1.0f, a[i] + o[i]);
}

Grid obstacleProbability(const Scene& scene, const GridGeometry& world, const ObstacleOptions& options) {
  ObstacleGrid g;
  const std::vector<ObstacleShape> shapes = sceneObstacleShapes(scene);
  Grid occupancy = g.compute(shapes, world, options);
  if (scene.map) addOccupancy(occupancy, mapOccupancy(scene, world, options.robotRadius));
  return occupancy;
}

void applyObstacles(Grid& probability, const Grid& occupancy) {
  applyObstacles(probability, occupancy, CellWindow::all(probability.geometry()));
}

void applyObstacles(Grid& probability, const Grid& occupancy, const CellWindow& window) {
  ARPLACE_REQUIRE(probability.geometry() == occupancy.geometry(), "obstacle grid must match the ARPlace's cells");
  float* const p = probability.data().data();
  const float* const o = occupancy.data().data();
  forEachCellIn(probability.geometry(), window, [&](std::size_t i) { p[i] *= 1.0f - std::clamp(o[i], 0.0f, 1.0f); });
}

}  // namespace arplace
