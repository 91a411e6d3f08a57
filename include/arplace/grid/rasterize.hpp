#pragma once
/// @file rasterize.hpp
/// Exact scanline rasterisation of polygons and accumulation of coverage counts (the "sum over
/// classification boundaries" step of dissertation Algorithm 2).
///
/// A cell counts as covered when its centre is inside the polygon (even-odd rule; a centre exactly
/// on a horizontal edge line belongs to the polygon above it: crossing rule (a.y <= y) != (b.y <= y);
/// along a row, centres x with x0 <= x < x1 between a crossing pair are inside).

#include "arplace/grid/grid.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace arplace {

/// Counts, per cell, how many of the added polygons contain the cell's centre.
/// Cost per polygon is O(vertices + covered rows * crossings), independent of the grid's size;
/// once warmed up (same geometry, polygons of at most the same size) it does not allocate.
class CoverageCounter {
 public:
  CoverageCounter() = default;
  explicit CoverageCounter(const GridGeometry& geometry) { reset(geometry); }

  /// Clears the counts and adopts `geometry` (reusing buffers).
  void reset(const GridGeometry& geometry);
  const GridGeometry& geometry() const { return geometry_; }

  /// Adds one to every cell whose centre lies inside `polygon` (any orientation, even-odd rule),
  /// shifted by `offset` [m] (the polygon's vertices are p + offset). Parts outside the grid are
  /// clipped; a polygon with fewer than 3 vertices covers nothing but still counts in
  /// polygonCount(). The result equals coverageNaive() exactly, ties included.
  /// @throws PreconditionError if a vertex or the offset is not finite
  void addPolygon(std::span<const Vector2> polygon, const Vector2& offset = Vector2::Zero());

  /// Number of polygons added since reset.
  int polygonCount() const { return polygons_; }

  /// Writes count * scale into `out` (re-shaped to this geometry).
  void writeTo(Grid& out, float scale) const;

 private:
  GridGeometry geometry_;
  int polygons_ = 0;
  // Difference buffer with one extra column per row: +1 at a span's first cell, -1 after its last.
  std::vector<std::int32_t> diff_;
  // Per-row crossing buckets reused between polygons: each crossing is stored as the index of the
  // first cell whose centre is at or right of it (clamped to [0, width]), which keeps the
  // comparison with cell centres exact.
  std::vector<std::int32_t> crossings_;
  std::vector<std::int32_t> crossingCount_;
  int bucketCapacity_ = 0;
};

/// Sets every cell whose centre lies inside `polygon` to `value` (others untouched).
void rasterizePolygon(std::span<const Vector2> polygon, Grid& grid, float value);

/// Reference implementation: for every cell, point-in-polygon of its centre against every polygon
/// (the dissertation's method). Used by tests and as the naive baseline of the benchmark.
void coverageNaive(std::span<const std::vector<Vector2>> polygons, std::span<const Vector2> offsets,
                   Grid& out, float scale);

}  // namespace arplace
