#pragma once
/// @file grid.hpp
/// Axis-aligned 2-D grids of floats and their algebra (max, product, weighted sum, mask, argmax).
///
/// Layout (docs/design.md §6): cell (ix, iy) covers [origin.x + ix*r, origin.x + (ix+1)*r) x
/// [origin.y + iy*r, ...); data is row-major starting at cell (0, 0), rows run along +x and
/// successive rows go +y; a cell's value stands for its centre. A grid lives in one frame (the world,
/// or the relative feature space of an edge); the frame is the caller's to know.

#include "arplace/base/types.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace arplace {

/// Where the cells of a grid are.
struct GridGeometry {
  Vector2 origin = Vector2::Zero();  ///< lower-left corner of cell (0, 0) [m]
  double resolution = 0.05;          ///< edge length of a cell [m/cell]
  int width = 0;                     ///< cells along x
  int height = 0;                    ///< cells along y

  std::size_t cellCount() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
  /// Centre of cell (ix, iy) [m].
  Vector2 cellCentre(int ix, int iy) const;
  /// The cell containing p (half-open cells), nullopt outside the grid.
  std::optional<Index2> cellOf(const Vector2& p) const;
  /// Row-major linear index of (ix, iy).
  std::size_t linearIndex(int ix, int iy) const { return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ix); }
  /// Upper-right corner of the last cell [m].
  Vector2 upperCorner() const;
  /// Same width and height, and resolution and origin equal within 1e-9 cells (round-off).
  bool operator==(const GridGeometry& other) const;

  /// The smallest grid of cells of `resolution` whose lattice contains the origin (0, 0) as a cell
  /// corner and which covers [xmin, xmax] x [ymin, ymax]: origin = floor(min / r) * r, size
  /// ceil(max / r) - floor(min / r) cells (at least 1), where a bound within 1e-9 cells of a lattice
  /// line counts as on it (so [0, 2] at 0.05 m is 40 cells, not 41).
  /// @throws PreconditionError for a non-positive resolution or an empty or non-finite box
  static GridGeometry covering(double xmin, double ymin, double xmax, double ymax, double resolution);
};

/// A grid of float values over a GridGeometry. Value type with defaulted copy and move.
class Grid {
 public:
  Grid() = default;
  /// @throws PreconditionError for a negative size or a non-positive or non-finite resolution
  explicit Grid(const GridGeometry& geometry, float value = 0.0f);

  const GridGeometry& geometry() const { return geometry_; }
  int width() const { return geometry_.width; }
  int height() const { return geometry_.height; }

  float& at(int ix, int iy) { return data_[geometry_.linearIndex(ix, iy)]; }
  float at(int ix, int iy) const { return data_[geometry_.linearIndex(ix, iy)]; }
  std::span<float> data() { return data_; }
  std::span<const float> data() const { return data_; }

  void fill(float value);
  /// Re-shapes to `geometry` (reusing capacity: no allocation when it does not grow) and fills.
  void reset(const GridGeometry& geometry, float value = 0.0f);

 private:
  GridGeometry geometry_;
  std::vector<float> data_;
};

/// The cell with the largest value; ties go to the first in row-major order.
struct CellValue {
  int ix = -1;
  int iy = -1;
  float value = 0.0f;
  bool valid() const { return ix >= 0; }
};

/// Argmax over all cells; invalid for an empty grid. NaN cells are ignored.
CellValue argmax(const Grid& grid);

/// How deep each cell lies inside the region {value >= level}: the chamfer distance in cells (1
/// per straight step, sqrt(2) per diagonal step) from the cell's centre to the nearest cell below
/// the level, NaN or outside the grid; 0 for cells that are not in the region. A cell of the region
/// on the grid's rim has depth 1 (the outside counts as below the level: nothing is known there).
std::vector<float> depthInside(const Grid& grid, float level);

/// The candidate (linear cell index) that lies deepest inside {value >= level} (depthInside);
/// ties go to the first candidate. Every candidate must be in the region.
/// @throws PreconditionError for no candidates, an index outside the grid or a cell below the level
std::size_t deepestOf(const Grid& grid, float level, std::span<const std::size_t> candidates);

/// Argmax whose ties go to the tied cell deepest inside the plateau {value >= max} (deepestOf),
/// then to the first in row-major order. On a plateau of equal values this is the cell with the
/// most room around it: a robot that misses it by a little still stands on the plateau, where the
/// first cell in row-major order lies on the plateau's rim. Equal to argmax when the maximum is
/// unique. Invalid for an empty grid or one of NaNs only.
CellValue argmaxDeepest(const Grid& grid);

/// A rectangle of cells [ix0, ix1) x [iy0, iy1) of a grid; empty when either range is.
struct CellWindow {
  int ix0 = 0, iy0 = 0, ix1 = 0, iy1 = 0;
  bool empty() const { return ix1 <= ix0 || iy1 <= iy0; }
  /// The smallest window holding both (an empty one adds nothing).
  CellWindow unite(const CellWindow& other) const;
  /// The cells in both (empty when they do not overlap).
  CellWindow intersect(const CellWindow& other) const;
  /// Every cell of `g`.
  static CellWindow all(const GridGeometry& g) { return {0, 0, g.width, g.height}; }
};

/// Calls f(i) with the row-major index i of every cell of `window` clipped to `geometry`, row by
/// row: the one loop of the windowed grid operations.
template <class F>
void forEachCellIn(const GridGeometry& geometry, const CellWindow& window, F&& f) {
  const int ix0 = window.ix0 > 0 ? window.ix0 : 0, iy0 = window.iy0 > 0 ? window.iy0 : 0;
  const int ix1 = window.ix1 < geometry.width ? window.ix1 : geometry.width;
  const int iy1 = window.iy1 < geometry.height ? window.iy1 : geometry.height;
  for (int iy = iy0; iy < iy1; ++iy)
    for (std::size_t i = geometry.linearIndex(ix0, iy), end = i + static_cast<std::size_t>(ix1 > ix0 ? ix1 - ix0 : 0);
         i < end; ++i)
      f(i);
}

/// The smallest window holding every cell > 0 (empty when there is none; NaN cells are not > 0).
CellWindow supportWindow(const Grid& grid);
/// The same when every cell > 0 lies in `within`: only its cells are visited.
CellWindow supportWindow(const Grid& grid, const CellWindow& within);
/// The largest value among the cells of `window` and 0 (NaN cells ignored): max(0, argmax) of a
/// grid that is <= 0 outside the window.
float maxIn(const Grid& grid, const CellWindow& window);

/// Sets the cells of `window` (clipped to the grid) to `value`.
void fillWindow(Grid& grid, const CellWindow& window, float value);

/// Makes `grid` a grid of `value` on `geometry`, re-using its buffer: when it is on `geometry`
/// already and holds `value` outside `written` (the cells its last use wrote), only `written` is
/// filled; otherwise the whole grid is made anew.
void refill(Grid& grid, const GridGeometry& geometry, float value, const CellWindow& written);
/// The same for per-cell values kept beside a grid (labels, arms, schemes): filled on `written`
/// when it has one entry per cell of `geometry`, else assigned anew.
template <class T>
void refill(std::vector<T>& cells, const GridGeometry& geometry, T value, const CellWindow& written) {
  if (cells.size() != geometry.cellCount()) {
    cells.assign(geometry.cellCount(), value);
    return;
  }
  forEachCellIn(geometry, written, [&](std::size_t i) { cells[i] = value; });
}

/// acc = max(acc, other) per cell. @throws PreconditionError if the geometries differ.
void maxInto(Grid& acc, const Grid& other);
/// acc = max(acc, other) per cell, and labels[cell] = label where other is strictly larger.
/// `labels` must have one entry per cell.
void maxIntoLabelled(Grid& acc, std::span<std::int16_t> labels, const Grid& other, std::int16_t label);
/// The same on the cells of `window` only (clipped to the grid): equal to the whole-grid version
/// when `other` is 0 outside the window and acc >= 0.
void maxIntoLabelled(Grid& acc, std::span<std::int16_t> labels, const Grid& other, std::int16_t label,
                     const CellWindow& window);
/// acc *= other per cell.
void multiplyInto(Grid& acc, const Grid& other);
/// The same on the cells of `window` only (clipped to the grid): equal to the whole-grid version
/// when acc is 0 outside the window and `other` finite.
void multiplyInto(Grid& acc, const Grid& other, const CellWindow& window);
/// acc += weight * other per cell.
void addScaledInto(Grid& acc, const Grid& other, float weight);
/// The same on the cells of `window` only (clipped to the grid): equal to the whole-grid version
/// when `other` is 0 outside the window.
void addScaledInto(Grid& acc, const Grid& other, float weight, const CellWindow& window);
/// Sets acc to 0 wherever mask is 0 (mask values are taken as booleans: != 0 keeps the cell).
void maskInto(Grid& acc, const Grid& mask);
/// Sum of all cells.
double sum(const Grid& grid);
/// Largest |a - b| over all cells; equal values (also equal infinities) and cells NaN in both count
/// as 0, a cell NaN in only one as infinity. @throws PreconditionError if the geometries differ.
double maxAbsDifference(const Grid& a, const Grid& b);

}  // namespace arplace
