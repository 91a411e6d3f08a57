#include "arplace/grid/grid.hpp"

#include "arplace/base/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arplace {
namespace {

// Tolerance (in cells) within which a box bound is taken to lie on a lattice line, so that
// 2.0 / 0.05 = 39.99999999999999 still gives 40 cells.
constexpr double kLatticeSnap = 1e-9;

double snapToInteger(double q) {
  const double n = std::round(q);
  return std::abs(q - n) <= kLatticeSnap * std::max(1.0, std::abs(q)) ? n : q;
}

void requireSameGeometry(const Grid& a, const Grid& b) {
  ARPLACE_REQUIRE(a.geometry() == b.geometry(), "grids must have the same geometry");
}

}  // namespace

Vector2 GridGeometry::cellCentre(int ix, int iy) const {
  return {origin.x() + (ix + 0.5) * resolution, origin.y() + (iy + 0.5) * resolution};
}

std::optional<Index2> GridGeometry::cellOf(const Vector2& p) const {
  const double u = std::floor((p.x() - origin.x()) / resolution);
  const double v = std::floor((p.y() - origin.y()) / resolution);
  // Written so that NaN compares false and falls out.
  if (!(u >= 0.0 && u < width && v >= 0.0 && v < height)) return std::nullopt;
  return Index2(static_cast<int>(u), static_cast<int>(v));
}

Vector2 GridGeometry::upperCorner() const {
  return {origin.x() + width * resolution, origin.y() + height * resolution};
}

bool GridGeometry::operator==(const GridGeometry& other) const {
  // Lattices built by covering() for the same box are bit-identical; a relative tolerance of 1e-9
  // cells absorbs round-off of geometries computed along different routes.
  const double tol = 1e-9 * std::max(resolution, other.resolution);
  return width == other.width && height == other.height && std::abs(resolution - other.resolution) <= tol &&
         std::abs(origin.x() - other.origin.x()) <= tol && std::abs(origin.y() - other.origin.y()) <= tol;
}

GridGeometry GridGeometry::covering(double xmin, double ymin, double xmax, double ymax, double resolution) {
  ARPLACE_REQUIRE(std::isfinite(resolution) && resolution > 0.0, "grid resolution must be positive and finite");
  ARPLACE_REQUIRE(std::isfinite(xmin) && std::isfinite(ymin) && std::isfinite(xmax) && std::isfinite(ymax),
                  "grid box must be finite");
  ARPLACE_REQUIRE(xmin <= xmax && ymin <= ymax, "grid box must not be empty");
  const double i0 = std::floor(snapToInteger(xmin / resolution));
  const double j0 = std::floor(snapToInteger(ymin / resolution));
  const double i1 = std::ceil(snapToInteger(xmax / resolution));
  const double j1 = std::ceil(snapToInteger(ymax / resolution));
  constexpr double kMaxCells = std::numeric_limits<int>::max() / 4;
  ARPLACE_REQUIRE(i1 - i0 <= kMaxCells && j1 - j0 <= kMaxCells, "grid box too large for its resolution");
  GridGeometry g;
  g.resolution = resolution;
  g.origin = Vector2(i0 * resolution, j0 * resolution);
  // A box of zero extent on a lattice line still gets one cell (half-open cells contain their
  // lower corner).
  g.width = std::max(1, static_cast<int>(i1 - i0));
  g.height = std::max(1, static_cast<int>(j1 - j0));
  return g;
}

Grid::Grid(const GridGeometry& geometry, float value) { reset(geometry, value); }

void Grid::fill(float value) { std::fill(data_.begin(), data_.end(), value); }

void Grid::reset(const GridGeometry& geometry, float value) {
  ARPLACE_REQUIRE(geometry.width >= 0 && geometry.height >= 0, "grid size must not be negative");
  ARPLACE_REQUIRE(std::isfinite(geometry.resolution) && geometry.resolution > 0.0,
                  "grid resolution must be positive and finite");
  ARPLACE_REQUIRE(std::isfinite(geometry.origin.x()) && std::isfinite(geometry.origin.y()),
                  "grid origin must be finite");
  geometry_ = geometry;
  data_.assign(geometry.cellCount(), value);  // reuses capacity when it does not grow
}

CellValue argmax(const Grid& grid) {
  CellValue best;
  const std::span<const float> d = grid.data();
  std::size_t bestIndex = d.size();
  float bestValue = 0.0f;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const float v = d[i];
    if (std::isnan(v)) continue;
    if (bestIndex == d.size() || v > bestValue) {
      bestIndex = i;
      bestValue = v;
    }
  }
  if (bestIndex == d.size()) return best;
  const auto w = static_cast<std::size_t>(grid.width());
  best.ix = static_cast<int>(bestIndex % w);
  best.iy = static_cast<int>(bestIndex / w);
  best.value = bestValue;
  return best;
}

std::vector<float> depthInside(const Grid& grid, float level) {
  const int w = grid.width();
  const int h = grid.height();
  const std::span<const float> d = grid.data();
  constexpr float kDeep = std::numeric_limits<float>::infinity();
  const float diagonal = std::sqrt(2.0f);
  std::vector<float> depth(d.size(), 0.0f);
  for (std::size_t i = 0; i < d.size(); ++i) depth[i] = (d[i] >= level) ? kDeep : 0.0f;  // NaN: below
  // Two-pass chamfer transform; a neighbour outside the grid is at distance 0.
  const auto at = [&](int ix, int iy) { return (ix < 0 || ix >= w || iy < 0 || iy >= h) ? 0.0f : depth[iy * w + ix]; };
  for (int iy = 0; iy < h; ++iy)
    for (int ix = 0; ix < w; ++ix) {
      float& v = depth[iy * w + ix];
      if (v == 0.0f) continue;
      v = std::min({v, at(ix - 1, iy) + 1.0f, at(ix, iy - 1) + 1.0f, at(ix - 1, iy - 1) + diagonal,
                    at(ix + 1, iy - 1) + diagonal});
    }
  for (int iy = h - 1; iy >= 0; --iy)
    for (int ix = w - 1; ix >= 0; --ix) {
      float& v = depth[iy * w + ix];
      if (v == 0.0f) continue;
      v = std::min({v, at(ix + 1, iy) + 1.0f, at(ix, iy + 1) + 1.0f, at(ix + 1, iy + 1) + diagonal,
                    at(ix - 1, iy + 1) + diagonal});
    }
  return depth;
}

std::size_t deepestOf(const Grid& grid, float level, std::span<const std::size_t> candidates) {
  ARPLACE_REQUIRE(!candidates.empty(), "at least one candidate cell");
  const std::span<const float> d = grid.data();
  for (const std::size_t c : candidates) {
    ARPLACE_REQUIRE(c < d.size(), "candidate cell outside the grid");
    ARPLACE_REQUIRE(d[c] >= level, "candidate cell below the level");
  }
  if (candidates.size() == 1) return candidates.front();
  const std::vector<float> depth = depthInside(grid, level);
  std::size_t best = candidates.front();
  for (const std::size_t c : candidates)
    if (depth[c] > depth[best]) best = c;
  return best;
}

CellValue argmaxDeepest(const Grid& grid) {
  CellValue best = argmax(grid);
  if (!best.valid()) return best;
  const std::span<const float> d = grid.data();
  std::vector<std::size_t> tied;
  for (std::size_t i = 0; i < d.size(); ++i)
    if (d[i] == best.value) tied.push_back(i);
  const std::size_t i = deepestOf(grid, best.value, tied);
  const auto w = static_cast<std::size_t>(grid.width());
  best.ix = static_cast<int>(i % w);
  best.iy = static_cast<int>(i / w);
  return best;
}

void maxInto(Grid& acc, const Grid& other) {
  requireSameGeometry(acc, other);
  float* a = acc.data().data();
  const float* o = other.data().data();
  const std::size_t n = acc.data().size();
  for (std::size_t i = 0; i < n; ++i) a[i] = o[i] > a[i] ? o[i] : a[i];
}

CellWindow CellWindow::unite(const CellWindow& other) const {
  if (other.empty()) return *this;
  if (empty()) return other;
  return {std::min(ix0, other.ix0), std::min(iy0, other.iy0), std::max(ix1, other.ix1), std::max(iy1, other.iy1)};
}

CellWindow supportWindow(const Grid& grid) { return supportWindow(grid, CellWindow::all(grid.geometry())); }

CellWindow supportWindow(const Grid& grid, const CellWindow& within) {
  const int w = grid.width();
  const CellWindow c = within.intersect(CellWindow::all(grid.geometry()));
  const std::span<const float> d = grid.data();
  CellWindow out{w, grid.height(), 0, 0};
  for (int iy = c.iy0; iy < c.iy1; ++iy) {
    const float* row = d.data() + static_cast<std::size_t>(iy) * static_cast<std::size_t>(w);
    int first = -1, last = -1;
    for (int ix = c.ix0; ix < c.ix1; ++ix)
      if (row[ix] > 0.0f) {
        if (first < 0) first = ix;
        last = ix;
      }
    if (first < 0) continue;
    out.ix0 = std::min(out.ix0, first);
    out.ix1 = std::max(out.ix1, last + 1);
    out.iy0 = std::min(out.iy0, iy);
    out.iy1 = iy + 1;
  }
  if (out.empty()) return {};
  return out;
}

float maxIn(const Grid& grid, const CellWindow& window) {
  const float* const d = grid.data().data();
  float m = 0.0f;
  forEachCellIn(grid.geometry(), window, [&](std::size_t i) { m = d[i] > m ? d[i] : m; });
  return m;
}

CellWindow CellWindow::intersect(const CellWindow& other) const {
  const CellWindow w{std::max(ix0, other.ix0), std::max(iy0, other.iy0), std::min(ix1, other.ix1),
                     std::min(iy1, other.iy1)};
  return w.empty() ? CellWindow{} : w;
}

void fillWindow(Grid& grid, const CellWindow& window, float value) {
  float* g = grid.data().data();
  forEachCellIn(grid.geometry(), window, [&](std::size_t i) { g[i] = value; });
}

void refill(Grid& grid, const GridGeometry& geometry, float value, const CellWindow& written) {
  if (grid.geometry() == geometry)
    fillWindow(grid, written, value);
  else
    grid.reset(geometry, value);
}

void maxIntoLabelled(Grid& acc, std::span<std::int16_t> labels, const Grid& other, std::int16_t label,
                     const CellWindow& window) {
  requireSameGeometry(acc, other);
  ARPLACE_REQUIRE(labels.size() == acc.data().size(), "labels must have one entry per cell");
  float* a = acc.data().data();
  const float* o = other.data().data();
  std::int16_t* l = labels.data();
  forEachCellIn(acc.geometry(), window, [&](std::size_t i) {
    const bool larger = o[i] > a[i];
    a[i] = larger ? o[i] : a[i];
    l[i] = larger ? label : l[i];
  });
}

void addScaledInto(Grid& acc, const Grid& other, float weight, const CellWindow& window) {
  requireSameGeometry(acc, other);
  float* a = acc.data().data();
  const float* o = other.data().data();
  forEachCellIn(acc.geometry(), window, [&](std::size_t i) { a[i] += weight * o[i]; });
}

void maxIntoLabelled(Grid& acc, std::span<std::int16_t> labels, const Grid& other, std::int16_t label) {
  requireSameGeometry(acc, other);
  ARPLACE_REQUIRE(labels.size() == acc.data().size(), "labels must have one entry per cell");
  float* a = acc.data().data();
  const float* o = other.data().data();
  std::int16_t* l = labels.data();
  const std::size_t n = acc.data().size();
  for (std::size_t i = 0; i < n; ++i) {
    const bool larger = o[i] > a[i];
    a[i] = larger ? o[i] : a[i];
    l[i] = larger ? label : l[i];
  }
}

void multiplyInto(Grid& acc, const Grid& other) {
  requireSameGeometry(acc, other);
  float* a = acc.data().data();
  const float* o = other.data().data();
  const std::size_t n = acc.data().size();
  for (std::size_t i = 0; i < n; ++i) a[i] *= o[i];
}

void multiplyInto(Grid& acc, const Grid& other, const CellWindow& window) {
  requireSameGeometry(acc, other);
  float* a = acc.data().data();
  const float* o = other.data().data();
  forEachCellIn(acc.geometry(), window, [&](std::size_t i) { a[i] *= o[i]; });
}

void addScaledInto(Grid& acc, const Grid& other, float weight) {
  requireSameGeometry(acc, other);
  float* a = acc.data().data();
  const float* o = other.data().data();
  const std::size_t n = acc.data().size();
  for (std::size_t i = 0; i < n; ++i) a[i] += weight * o[i];
}

void maskInto(Grid& acc, const Grid& mask) {
  requireSameGeometry(acc, mask);
  float* a = acc.data().data();
  const float* m = mask.data().data();
  const std::size_t n = acc.data().size();
  for (std::size_t i = 0; i < n; ++i) a[i] = m[i] != 0.0f ? a[i] : 0.0f;
}

double sum(const Grid& grid) {
  double s = 0.0;
  for (const float v : grid.data()) s += v;
  return s;
}

double maxAbsDifference(const Grid& a, const Grid& b) {
  requireSameGeometry(a, b);
  const std::span<const float> x = a.data();
  const std::span<const float> y = b.data();
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] == y[i]) continue;  // also equal infinities
    const bool nanX = std::isnan(x[i]), nanY = std::isnan(y[i]);
    if (nanX && nanY) continue;
    if (nanX || nanY) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, std::abs(static_cast<double>(x[i]) - static_cast<double>(y[i])));
  }
  return worst;
}

}  // namespace arplace
