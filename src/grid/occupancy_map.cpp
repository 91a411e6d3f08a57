#include "arplace/grid/occupancy_map.hpp"

#include "arplace/base/error.hpp"
#include "arplace/base/text.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace arplace {
namespace {

// An overlap of less than this (in map cells) is touching, not overlapping: it absorbs the
// round-off of coordinates up to 10^7 cells from the origin.
constexpr double kTouch = 1e-6;

}  // namespace

void validateOccupancyMap(const OccupancyMap& map, std::string_view source) {
  if (map.width < 1 || map.height < 1)
    throw InvalidInput(source, "map.cells",
                       "empty map (" + std::to_string(map.width) + " x " + std::to_string(map.height) + " cells)");
  const std::size_t count = static_cast<std::size_t>(map.width) * static_cast<std::size_t>(map.height);
  if (map.cells.size() != count)
    throw InvalidInput(source, "map.cells",
                       std::to_string(map.cells.size()) + " values for " + std::to_string(map.width) + " x " +
                           std::to_string(map.height) + " cells");
  if (!(std::isfinite(map.resolution) && map.resolution > 0.0))
    throw InvalidInput(source, "map.resolution", "must be a finite number > 0, got " + shortestDecimal(map.resolution));
  if (!std::isfinite(map.origin.x) || !std::isfinite(map.origin.y) || !std::isfinite(map.origin.yaw))
    throw InvalidInput(source, "map.origin", "not a finite pose");
  for (std::size_t i = 0; i < count; ++i) {
    const int v = map.cells[i];
    if (v < -1 || v > 100)
      throw InvalidInput(source, "map.cells",
                         "value " + std::to_string(v) + " at cell (" + std::to_string(i % map.width) + ", " +
                             std::to_string(i / map.width) + ") is neither -1 nor 0..100");
  }
}

std::array<double, 4> mapExtent(const OccupancyMap& map) {
  const double w = map.width * map.resolution;
  const double h = map.height * map.resolution;
  std::array<double, 4> box{map.origin.x, map.origin.y, map.origin.x, map.origin.y};
  for (const Vector2& corner : {Vector2(w, 0.0), Vector2(0.0, h), Vector2(w, h)}) {
    const Vector2 p = map.origin.transformPoint(corner);
    box[0] = std::min(box[0], p.x());
    box[1] = std::min(box[1], p.y());
    box[2] = std::max(box[2], p.x());
    box[3] = std::max(box[3], p.y());
  }
  return box;
}

Grid resampleOccupancy(const OccupancyMap& map, UnknownCells unknown, const GridGeometry& world) {
  try {
    validateOccupancyMap(map, "map");
  } catch (const InvalidInput& e) {
    ARPLACE_REQUIRE(false, e.what());
  }
  const float unknownValue = unknown == UnknownCells::Occupied ? 1.0f : 0.0f;
  const auto valueOf = [&](long i, long j) {
    const int v = map.at(static_cast<int>(i), static_cast<int>(j));
    return v < 0 ? unknownValue : static_cast<float>(v) / 100.0f;
  };
  // World to map-cell units: u = R(-yaw) (p - origin) / resolution.
  const double c = std::cos(map.origin.yaw), s = std::sin(map.origin.yaw);
  const bool aligned = map.origin.yaw == 0.0;
  const double scale = 1.0 / map.resolution;
  const auto toMap = [&](double x, double y) {
    const double dx = x - map.origin.x, dy = y - map.origin.y;
    return Vector2((c * dx + s * dy) * scale, (-s * dx + c * dy) * scale);
  };
  // The world axes in map units, and a world cell's side along them.
  const Vector2 ex(c, -s), ey(s, c);
  const double side = world.resolution * scale;
  const auto clampIndex = [](double v, long size) {
    return static_cast<long>(std::clamp(v, 0.0, static_cast<double>(size) - 1.0));
  };

  Grid out(world, 0.0f);
  for (int iy = 0; iy < world.height; ++iy) {
    for (int ix = 0; ix < world.width; ++ix) {
      const double x0 = world.origin.x() + ix * world.resolution, y0 = world.origin.y() + iy * world.resolution;
      const Vector2 corners[4] = {toMap(x0, y0), toMap(x0 + world.resolution, y0), toMap(x0, y0 + world.resolution),
                                  toMap(x0 + world.resolution, y0 + world.resolution)};
      double u0 = corners[0].x(), u1 = u0, v0 = corners[0].y(), v1 = v0;
      for (const Vector2& p : corners) {
        u0 = std::min(u0, p.x());
        u1 = std::max(u1, p.x());
        v0 = std::min(v0, p.y());
        v1 = std::max(v1, p.y());
      }
      const long i0 = clampIndex(std::floor(u0 + kTouch), map.width);
      const long i1 = clampIndex(std::ceil(u1 - kTouch) - 1.0, map.width);
      const long j0 = clampIndex(std::floor(v0 + kTouch), map.height);
      const long j1 = clampIndex(std::ceil(v1 - kTouch) - 1.0, map.height);
      // The world cell's extent along the world axes, for the separating-axis test of a rotation.
      const double ax = corners[0].dot(ex), ay = corners[0].dot(ey);
      // A world cell that reaches outside the map by more than touching overlaps the unknown.
      bool outside = false;
      for (const Vector2& p : corners)
        outside = outside || p.x() < -kTouch || p.y() < -kTouch || p.x() > map.width + kTouch ||
                  p.y() > map.height + kTouch;
      float best = outside ? unknownValue : 0.0f;
      if (u1 - kTouch <= 0.0 || v1 - kTouch <= 0.0 || u0 + kTouch >= map.width || v0 + kTouch >= map.height) {
        out.at(ix, iy) = best;  // no map cell overlaps it
        continue;
      }
      for (long j = j0; j <= j1 && best < 1.0f; ++j) {
        for (long i = i0; i <= i1 && best < 1.0f; ++i) {
          const float v = valueOf(i, j);
          if (v <= best) continue;
          if (!aligned) {
            double px0 = 1e300, px1 = -1e300, py0 = 1e300, py1 = -1e300;
            for (const Vector2& q : {Vector2(i, j), Vector2(i + 1, j), Vector2(i, j + 1), Vector2(i + 1, j + 1)}) {
              px0 = std::min(px0, q.dot(ex));
              px1 = std::max(px1, q.dot(ex));
              py0 = std::min(py0, q.dot(ey));
              py1 = std::max(py1, q.dot(ey));
            }
            if (std::min(px1, ax + side) - std::max(px0, ax) <= kTouch ||
                std::min(py1, ay + side) - std::max(py0, ay) <= kTouch)
              continue;
          }
          best = v;
        }
      }
      out.at(ix, iy) = best;
    }
  }
  return out;
}

Grid growOccupancy(const Grid& occupancy, double radius) {
  ARPLACE_REQUIRE(std::isfinite(radius) && radius >= 0.0, "grow radius must be finite and >= 0");
  Grid out = occupancy;
  const GridGeometry& g = occupancy.geometry();
  // The disc: offsets whose square lies closer than the radius to the centre cell's centre.
  const double reach = radius / g.resolution;
  const int n = static_cast<int>(std::ceil(reach + 0.5));
  std::vector<std::pair<int, int>> disc;
  for (int dy = -n; dy <= n; ++dy) {
    for (int dx = -n; dx <= n; ++dx) {
      const double gx = std::max(std::abs(dx) - 0.5, 0.0), gy = std::max(std::abs(dy) - 0.5, 0.0);
      if ((dx != 0 || dy != 0) && gx * gx + gy * gy < reach * reach) disc.emplace_back(dx, dy);
    }
  }
  if (disc.empty()) return out;
  const auto lower = [&](int ix, int iy, float v) {
    return ix < 0 || iy < 0 || ix >= g.width || iy >= g.height || occupancy.at(ix, iy) < v;
  };
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const float v = occupancy.at(ix, iy);
      if (!(v > 0.0f)) continue;
      if (!lower(ix - 1, iy, v) && !lower(ix + 1, iy, v) && !lower(ix, iy - 1, v) && !lower(ix, iy + 1, v)) continue;
      for (const auto& [dx, dy] : disc) {
        const int x = ix + dx, y = iy + dy;
        if (x < 0 || y < 0 || x >= g.width || y >= g.height) continue;
        float& cell = out.at(x, y);
        cell = std::max(cell, v);
      }
    }
  }
  return out;
}

}  // namespace arplace
