#include "arplace/grid/resample.hpp"

#include "arplace/base/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace arplace {
namespace {

// Interpolation fractions within this many cells of a lattice line are snapped to it, so that
// aligned lattices (identity, quarter turns about cell corners) reproduce values exactly.
constexpr double kSnap = 1e-9;

// dst cell range [lo, hi) whose centres may fall inside the S-box [x0, x1] x [y0, y1] mapped by
// dstFromSrc into D (its bounding box, widened by a cell).
struct CellRange {
  int ix0 = 0, ix1 = 0, iy0 = 0, iy1 = 0;
};

CellRange reachableCells(const GridGeometry& d, const Pose2& dstFromSrc, double x0, double y0, double x1,
                         double y1) {
  double xmin = kInf, ymin = kInf, xmax = -kInf, ymax = -kInf;
  for (const Vector2& c : {Vector2(x0, y0), Vector2(x1, y0), Vector2(x1, y1), Vector2(x0, y1)}) {
    const Vector2 p = dstFromSrc.transformPoint(c);
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  auto clampIndex = [](double v, int n) {
    if (!(v > 0.0)) return 0;  // also NaN
    if (v >= n) return n;
    return static_cast<int>(v);
  };
  CellRange r;
  const double inv = 1.0 / d.resolution;
  r.ix0 = clampIndex(std::floor((xmin - d.origin.x()) * inv - 0.5) - 1.0, d.width);
  r.ix1 = clampIndex(std::ceil((xmax - d.origin.x()) * inv - 0.5) + 2.0, d.width);
  r.iy0 = clampIndex(std::floor((ymin - d.origin.y()) * inv - 0.5) - 1.0, d.height);
  r.iy1 = clampIndex(std::ceil((ymax - d.origin.y()) * inv - 0.5) + 2.0, d.height);
  return r;
}

// Splits a coordinate in source-centre units into a base index and a fraction in [0, 1).
inline void split(double u, int& i0, double& f) {
  const double fl = std::floor(u);
  f = u - fl;
  i0 = static_cast<int>(fl);
  if (f < kSnap) {
    f = 0.0;
  } else if (f > 1.0 - kSnap) {
    f = 0.0;
    ++i0;
  }
}

void requireResampleArgs(const Grid& src, const Pose2& dstFromSrc, const Grid& dst) {
  ARPLACE_REQUIRE(&src != &dst, "resampling needs distinct source and destination grids");
  ARPLACE_REQUIRE(dstFromSrc.isFinite(), "resampling pose must be finite");
}

// The source coordinate of dst cell centres is affine in the cell index: u = u0 + ix * ux + iy * uy
// (and v likewise), u in source-centre units when `centreUnits` (cell (i, j) centre at u = i) or in
// source-cell units otherwise (cell i covers [i, i+1)).
struct AffineMap {
  double u0, ux, uy, v0, vx, vy;
};

AffineMap sourceCoordinates(const GridGeometry& gs, const GridGeometry& gd, const Pose2& dstFromSrc, bool centreUnits) {
  const double c = std::cos(dstFromSrc.yaw), s = std::sin(dstFromSrc.yaw);
  const double invRs = 1.0 / gs.resolution, rd = gd.resolution;
  // p_S = R^T (p_D - t) at the centre of dst cell (0, 0).
  const double dx = gd.origin.x() + 0.5 * rd - dstFromSrc.x, dy = gd.origin.y() + 0.5 * rd - dstFromSrc.y;
  const double shift = centreUnits ? 0.5 : 0.0;
  AffineMap m;
  m.u0 = (c * dx + s * dy - gs.origin.x()) * invRs - shift;
  m.v0 = (-s * dx + c * dy - gs.origin.y()) * invRs - shift;
  m.ux = c * rd * invRs;
  m.uy = s * rd * invRs;
  m.vx = -s * rd * invRs;
  m.vy = c * rd * invRs;
  return m;
}

// Narrows [ix0, ix1) to the cells whose u = a + ix * b may lie in (lo, hi), widened by a cell.
void narrowRange(double a, double b, double lo, double hi, int& ix0, int& ix1) {
  if (ix0 >= ix1) return;
  if (std::abs(b) < 1e-12) {
    if (!(a > lo - 1e-6 && a < hi + 1e-6)) ix1 = ix0;  // the per-cell test decides the rest
    return;
  }
  double t0 = (lo - a) / b, t1 = (hi - a) / b;
  if (t0 > t1) std::swap(t0, t1);
  const double f0 = std::floor(t0) - 1.0, f1 = std::ceil(t1) + 2.0;
  if (f0 > ix0) ix0 = f0 >= ix1 ? ix1 : static_cast<int>(f0);
  if (f1 < ix1) ix1 = f1 <= ix0 ? ix0 : static_cast<int>(f1);
}

}  // namespace

CellWindow resampleIntoWindow(const Grid& src, const Pose2& dstFromSrc, Grid& dst) {
  requireResampleArgs(src, dstFromSrc, dst);
  const GridGeometry& gs = src.geometry();
  const GridGeometry& gd = dst.geometry();
  const int ws = gs.width, hs = gs.height;
  if (ws == 0 || hs == 0 || gd.width == 0 || gd.height == 0) return {};
  const double rs = gs.resolution;
  // Bilinear support with the zero ring: centres of cells -1 and ws, i.e. half a cell beyond src.
  const CellRange cr = reachableCells(gd, dstFromSrc, gs.origin.x() - 0.5 * rs, gs.origin.y() - 0.5 * rs,
                                      gs.origin.x() + (ws + 0.5) * rs, gs.origin.y() + (hs + 0.5) * rs);
  const CellWindow window{cr.ix0, cr.iy0, cr.ix1, cr.iy1};
  fillWindow(dst, window, 0.0f);
  const AffineMap m = sourceCoordinates(gs, gd, dstFromSrc, true);
  const float* sd = src.data().data();
  const auto sstride = static_cast<std::size_t>(ws);
  auto at = [&](int i, int j) -> double {
    if (i < 0 || i >= ws || j < 0 || j >= hs) return 0.0;
    return sd[static_cast<std::size_t>(j) * sstride + static_cast<std::size_t>(i)];
  };
  for (int iy = cr.iy0; iy < cr.iy1; ++iy) {
    const double ur = m.u0 + iy * m.uy, vr = m.v0 + iy * m.vy;
    int ix0 = cr.ix0, ix1 = cr.ix1;
    narrowRange(ur, m.ux, -1.0, ws, ix0, ix1);
    narrowRange(vr, m.vx, -1.0, hs, ix0, ix1);
    float* row = dst.data().data() + static_cast<std::size_t>(iy) * static_cast<std::size_t>(gd.width);
    for (int ix = ix0; ix < ix1; ++ix) {
      const double u = ur + ix * m.ux, v = vr + ix * m.vx;
      if (!(u > -1.0 && u < ws && v > -1.0 && v < hs)) continue;
      int i0, j0;
      double fx, fy;
      split(u, i0, fx);
      split(v, j0, fy);
      double val;
      if (i0 >= 0 && i0 + 1 < ws && j0 >= 0 && j0 + 1 < hs) {
        const float* p = sd + static_cast<std::size_t>(j0) * sstride + static_cast<std::size_t>(i0);
        val = (1.0 - fy) * ((1.0 - fx) * p[0] + fx * p[1]) + fy * ((1.0 - fx) * p[sstride] + fx * p[sstride + 1]);
      } else {
        val = (1.0 - fy) * ((1.0 - fx) * at(i0, j0) + (fx > 0.0 ? fx * at(i0 + 1, j0) : 0.0));
        if (fy > 0.0) val += fy * ((1.0 - fx) * at(i0, j0 + 1) + (fx > 0.0 ? fx * at(i0 + 1, j0 + 1) : 0.0));
      }
      row[ix] = static_cast<float>(val);
    }
  }
  return window;
}

void resampleInto(const Grid& src, const Pose2& dstFromSrc, Grid& dst) {
  requireResampleArgs(src, dstFromSrc, dst);
  dst.fill(0.0f);
  resampleIntoWindow(src, dstFromSrc, dst);
}

void resampleNearestInto(const Grid& src, const Pose2& dstFromSrc, Grid& dst) {
  requireResampleArgs(src, dstFromSrc, dst);
  dst.fill(0.0f);
  const GridGeometry& gs = src.geometry();
  const GridGeometry& gd = dst.geometry();
  const int ws = gs.width, hs = gs.height;
  if (ws == 0 || hs == 0 || gd.width == 0 || gd.height == 0) return;
  const double rs = gs.resolution;
  const CellRange cr = reachableCells(gd, dstFromSrc, gs.origin.x(), gs.origin.y(), gs.origin.x() + ws * rs,
                                      gs.origin.y() + hs * rs);
  const AffineMap m = sourceCoordinates(gs, gd, dstFromSrc, false);
  const float* sd = src.data().data();
  for (int iy = cr.iy0; iy < cr.iy1; ++iy) {
    const double ur = m.u0 + iy * m.uy, vr = m.v0 + iy * m.vy;
    int ix0 = cr.ix0, ix1 = cr.ix1;
    narrowRange(ur, m.ux, 0.0, ws, ix0, ix1);
    narrowRange(vr, m.vx, 0.0, hs, ix0, ix1);
    float* row = dst.data().data() + static_cast<std::size_t>(iy) * static_cast<std::size_t>(gd.width);
    for (int ix = ix0; ix < ix1; ++ix) {
      const double u = std::floor(ur + ix * m.ux), v = std::floor(vr + ix * m.vx);
      if (!(u >= 0.0 && u < ws && v >= 0.0 && v < hs)) continue;
      row[ix] = sd[static_cast<std::size_t>(v) * static_cast<std::size_t>(ws) + static_cast<std::size_t>(u)];
    }
  }
}

void mirrorGridY(const Grid& in, Grid& out) {
  const GridGeometry& g = in.geometry();
  ARPLACE_REQUIRE(std::abs(g.origin.y() + g.height * g.resolution / 2.0) < 1e-9 * g.resolution,
                  "mirrorGridY needs a lattice symmetric about y = 0 (origin.y = -height*resolution/2)");
  const auto w = static_cast<std::size_t>(g.width);
  const int h = g.height;
  if (&in == &out) {
    float* d = out.data().data();
    for (int iy = 0; iy < h / 2; ++iy)
      std::swap_ranges(d + static_cast<std::size_t>(iy) * w, d + static_cast<std::size_t>(iy + 1) * w,
                       d + static_cast<std::size_t>(h - 1 - iy) * w);
    return;
  }
  out.reset(g);
  const float* s = in.data().data();
  float* d = out.data().data();
  for (int iy = 0; iy < h; ++iy)
    std::copy_n(s + static_cast<std::size_t>(h - 1 - iy) * w, w, d + static_cast<std::size_t>(iy) * w);
}

}  // namespace arplace
