#include "arplace/utility/passability.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/text.hpp"
#include "arplace/geometry/polygon.hpp"
#include "arplace/place/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace arplace {
namespace {

// Squared distance from p to the segment a-b [m^2].
double squaredDistanceToSegment(const Vector2& p, const Vector2& a, const Vector2& b) {
  const Vector2 ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).squaredNorm();
}

// The cells whose centres can lie within `polygon`'s bounding box grown by `radius` (cell centre
// = origin + (i + 0.5) r), clipped to the grid; empty (ix1 < ix0 or iy1 < iy0) when none.
struct CellBox {
  int ix0 = 0, iy0 = 0, ix1 = -1, iy1 = -1;
  double cells() const { return ix1 < ix0 || iy1 < iy0 ? 0.0 : (ix1 - ix0 + 1.0) * (iy1 - iy0 + 1.0); }
};

CellBox grownBox(const GridGeometry& g, std::span<const Vector2> polygon, double radius) {
  CellBox box;
  if (polygon.empty() || g.width <= 0 || g.height <= 0) return box;
  Vector2 lo = polygon.front();
  Vector2 hi = polygon.front();
  for (const Vector2& v : polygon) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const double r = g.resolution;
  // Clamped in double to [-1, size] before the cast, so that no box, however far or large,
  // overflows an int.
  const auto firstCell = [r](double bound, double origin, int size) {
    const double cell = std::floor((bound - origin) / r - 0.5);
    return static_cast<int>(std::clamp(cell, -1.0, static_cast<double>(size)));
  };
  box.ix0 = std::max(0, firstCell(lo.x() - radius, g.origin.x(), g.width));
  box.iy0 = std::max(0, firstCell(lo.y() - radius, g.origin.y(), g.height));
  box.ix1 = std::min(g.width - 1, firstCell(hi.x() + radius, g.origin.x(), g.width) + 1);
  box.iy1 = std::min(g.height - 1, firstCell(hi.y() + radius, g.origin.y(), g.height) + 1);
  return box;
}

}  // namespace

void markGrownPolygon(Grid& mask, std::span<const Vector2> polygon, double radius) {
  ARPLACE_REQUIRE(std::isfinite(radius) && radius >= 0.0, "grow radius must be finite and >= 0");
  for (const Vector2& v : polygon) ARPLACE_REQUIRE(v.allFinite(), "polygon vertices must be finite");
  const GridGeometry& g = mask.geometry();
  const CellBox box = grownBox(g, polygon, radius);
  const int ix0 = box.ix0, iy0 = box.iy0, ix1 = box.ix1, iy1 = box.iy1;
  const double radius2 = radius * radius;
  const std::size_t n = polygon.size();
  for (int iy = iy0; iy <= iy1; ++iy) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      float& cell = mask.at(ix, iy);
      if (cell != 0.0f) continue;
      const Vector2 c = g.cellCentre(ix, iy);
      bool blocked = n >= 3 && containsPoint(polygon, c);
      for (std::size_t i = 0; !blocked && radius > 0.0 && i < n; ++i) {
        blocked = squaredDistanceToSegment(c, polygon[i], polygon[(i + 1) % n]) < radius2;
      }
      if (blocked) cell = 1.0f;
    }
  }
}

Grid blockedCells(const Scene& scene, const GridGeometry& geometry, double robotRadius, const Grid* map) {
  // The catalog's robot_radius reaches the engine here first; its parser (io/catalog_yaml.cpp)
  // checks only > 0, so the range is an input error, not a broken precondition.
  if (!(robotRadius >= 0.0 && robotRadius <= kMaxRobotRadius))
    throw InvalidInput("catalog", "robot_radius",
                       "must be in [0, " + shortestDecimal(kMaxRobotRadius) + "] m, got " + shortestDecimal(robotRadius));
  std::vector<std::pair<std::string, Polygon>> outlines;  // field, world outline
  for (std::size_t i = 0; i < scene.tables.size(); ++i)
    outlines.emplace_back("tables[" + std::to_string(i) + "]", scene.tables[i].worldOutline());
  for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& obstacle = scene.obstacles[i];
    Polygon outline = centredRectangle(obstacle.length, obstacle.width);
    for (Vector2& v : outline) v = obstacle.pose.transformPoint(v);
    outlines.emplace_back("obstacles[" + std::to_string(i) + "]", std::move(outline));
  }
  // markGrownPolygon tests each cell of an outline's grown bounding box against every edge: one
  // 1000-vertex table whose box spans a 4-million-cell grid is 3.4e9 tests (about 5 s), and a
  // scene may hold 64 such tables and 256 obstacles. The work is capped so that the largest
  // accepted scene stays within seconds.
  double work = 0.0, largest = -1.0;
  std::size_t worst = 0;
  for (std::size_t i = 0; i < outlines.size(); ++i) {
    const double w = grownBox(geometry, outlines[i].second, robotRadius).cells() * static_cast<double>(outlines[i].second.size());
    work += w;
    if (w > largest) largest = w, worst = i;
  }
  if (work > kMaxPassabilityWork)
    throw InvalidInput(scene.source, outlines[worst].first,
                       "the passability mask needs " + shortestDecimal(work) +
                           " cell-edge tests (cells of each outline's bounding box grown by robot_radius x its "
                           "vertices; this outline " + shortestDecimal(largest) + "), more than the limit of " +
                           shortestDecimal(kMaxPassabilityWork));
  Grid mask(geometry, 0.0f);
  if (scene.map) {
    const Grid computed = map ? Grid() : mapOccupancy(scene, geometry, robotRadius);
    const Grid& occupancy = map ? *map : computed;
    ARPLACE_REQUIRE(occupancy.geometry() == geometry, "the map's occupancy must be on the mask's cells");
    const std::span<const float> o = occupancy.data();
    const std::span<float> m = mask.data();
    for (std::size_t i = 0; i < m.size(); ++i)
      if (o[i] >= 1.0f) m[i] = 1.0f;
  }
  for (const auto& [field, outline] : outlines) markGrownPolygon(mask, outline, robotRadius);
  return mask;
}

}  // namespace arplace
