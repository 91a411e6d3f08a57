#include "arplace/render/png.hpp"

#include "arplace/base/error.hpp"
#include "arplace/geometry/pose.hpp"
#include "arplace/geometry/table.hpp"
#include "arplace/grid/contour.hpp"
#include "arplace/io/atomic_file.hpp"

#include <Eigen/Eigenvalues>
#include <cairo.h>

#include "cairo_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string_view>
#include <utility>

namespace arplace::render {
namespace {

using namespace cairo_support;  // Cairo owners and helpers, the shared colours

// ---------------------------------------------------------------------------------------------
// Style. All sizes in pixels unless stated; world sizes in metres.

constexpr Colour kRed{0.84, 0.19, 0.15};
constexpr Colour kWhite{1.0, 1.0, 1.0};
constexpr Colour kGreen{0.10, 0.60, 0.20};
constexpr Colour kBlue{0.13, 0.35, 0.75};

constexpr Colour kObstacleFill{0.60, 0.60, 0.60};
constexpr Colour kObstacleLine{0.25, 0.25, 0.25};
constexpr Colour kRobot{0.10, 0.18, 0.55};
constexpr Colour kUncertainty{0.00, 0.55, 0.75};  // dark cyan, after the dissertation's Fig. 4.11
constexpr Colour kPolygon{0.00, 0.36, 0.10};

constexpr double kMarginLeft = 64.0;
constexpr double kMarginBottom = 46.0;
constexpr double kMarginTopTitle = 34.0;
constexpr double kMarginTopPlain = 14.0;
constexpr double kMarginRight = 104.0;
constexpr double kBarGap = 16.0;
constexpr double kUiReferencePlot = 600.0;  // [px] plot side up to which the ui scale is 1
constexpr double kMaxUiScale = 2.5;
constexpr double kMinBarHeight = 120.0;  // [px] the colour bar may be taller than a flat plot
constexpr double kBarWidth = 16.0;

constexpr double kTickFont = 11.0;
constexpr double kAxisFont = 12.0;
constexpr double kTitleFont = 14.0;
constexpr double kLabelFont = 10.0;

constexpr double kObjectRadius = 0.04;  // [m]
constexpr double kHandleLength = 0.06;  // [m], beyond the object's rim
constexpr double kBestMinSide = 7.0;    // [px]

Colour mix(const Colour& a, const Colour& b, double t) {
  return {a.r * (1.0 - t) + b.r * t, a.g * (1.0 - t) + b.g * t, a.b * (1.0 - t) + b.b * t};  // exact at t = 0, 1
}

Colour diverging(double t, const Colour& high) {
  if (!std::isfinite(t)) return kBlack;
  t = std::clamp(t, 0.0, 1.0);
  return t < 0.5 ? mix(kRed, kWhite, t / 0.5) : mix(kWhite, high, (t - 0.5) / 0.5);
}

std::uint32_t packRgb(const Colour& c) {
  auto byte = [](double v) { return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
  return (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
}

bool finite(const Vector2& v) { return v.allFinite(); }

std::string cairoFailure(const std::string& where, cairo_status_t status) {
  return where + ": " + cairo_status_to_string(status);
}

// ---------------------------------------------------------------------------------------------
// Small drawing helpers working in pixel coordinates of the layout.

void pathPolyline(cairo_t* cr, const PictureLayout& layout, const std::vector<Vector2>& world, bool closed) {
  bool started = false;
  for (const Vector2& p : world) {
    if (!finite(p)) continue;
    const Vector2 q = layout.toPixel(p);
    if (!started) {
      cairo_move_to(cr, q.x(), q.y());
      started = true;
    } else {
      cairo_line_to(cr, q.x(), q.y());
    }
  }
  if (started && closed) cairo_close_path(cr);
}

/// Points of the 2-sigma ellipse of a 2x2 covariance around `centre`; empty when the covariance is
/// not finite or the ellipse is smaller than half a pixel.
std::vector<Vector2> twoSigmaEllipse(const Vector2& centre, const Matrix2& cov, double pixelsPerMetre, int n = 72) {
  std::vector<Vector2> out;
  if (!cov.allFinite() || !finite(centre)) return out;
  const Matrix2 sym = 0.5 * (cov + cov.transpose());
  const Eigen::SelfAdjointEigenSolver<Matrix2> eig(sym);
  const Eigen::Vector2d radii = 2.0 * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  if (radii.maxCoeff() * pixelsPerMetre < 0.5) return out;
  const Matrix2 axes = eig.eigenvectors() * radii.asDiagonal();
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * kPi * k / n;
    out.push_back(centre + axes * Vector2(std::cos(t), std::sin(t)));
  }
  return out;
}

/// Convex hull (counter-clockwise, Andrew's monotone chain).
std::vector<Vector2> convexHull(std::vector<Vector2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vector2& a, const Vector2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (pts.size() < 3) return pts;
  auto cross = [](const Vector2& o, const Vector2& a, const Vector2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Vector2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 0) --k;
    hull[k++] = pts[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

/// The outline grown by the 2-sigma ellipse of its position covariance: the convex hull of the
/// Minkowski sum (exact for convex outlines). Empty when there is nothing to grow.
std::vector<Vector2> grownOutline(const std::vector<Vector2>& outline, const Matrix2& cov, double pixelsPerMetre) {
  const std::vector<Vector2> ellipse = twoSigmaEllipse(Vector2::Zero(), cov, pixelsPerMetre, 48);
  if (ellipse.empty()) return {};
  std::vector<Vector2> pts;
  pts.reserve(outline.size() * ellipse.size());
  for (const Vector2& v : outline) {
    if (!finite(v)) continue;
    for (const Vector2& e : ellipse) pts.push_back(v + e);
  }
  return convexHull(std::move(pts));
}

void strokeDashed(cairo_t* cr, double width, double u) {
  const double dashes[] = {5.0 * u, 3.0 * u};
  cairo_set_dash(cr, dashes, 2, 0.0);
  cairo_set_line_width(cr, width * u);
  cairo_stroke(cr);
  cairo_set_dash(cr, nullptr, 0, 0.0);
}

enum class Align { Left, Centre, Right };

/// Draws `text` with its baseline at y, horizontally aligned on x; with a white halo if asked.
void drawText(cairo_t* cr, std::string_view text, double x, double y, double size, Align align,
              bool bold = false, bool halo = false, const Colour& colour = kBlack) {
  const std::string s(text);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  double left = x - ext.x_bearing;
  if (align == Align::Centre) left = x - ext.x_bearing - ext.width / 2.0;
  if (align == Align::Right) left = x - ext.x_bearing - ext.width;
  cairo_move_to(cr, left, y);
  if (halo) {
    cairo_text_path(cr, s.c_str());
    cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
    cairo_set_line_width(cr, 0.3 * size);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_stroke(cr);
    cairo_move_to(cr, left, y);
  }
  setColour(cr, colour);
  cairo_show_text(cr, s.c_str());
}

/// Width of `text` at `size` [px].
double textWidth(cairo_t* cr, std::string_view text, double size, bool bold) {
  const std::string s(text);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  return ext.x_advance;
}

std::string formatNumber(double v, int decimals) {
  if (std::fabs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;  // no "-0.0"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

/// The largest 1-2-5 step that still puts at least `minCount` steps into `range`.
double niceStep(double range, double minCount) {
  const double raw = range / minCount;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (const double m : {2.0, 5.0}) {
    if (m * mag <= raw) step = m * mag;
  }
  return step;
}

int decimalsFor(double step) {
  return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

/// Axis tick spacing [m]: 0.5 m for extents up to 6 m, 1 m beyond (0.1 / 0.2 m below 1 m), made
/// coarser (1-2-5) until ticks are at least 40 px (times the ui scale) apart.
double axisStep(double extent, double pixelsPerMetre, double u) {
  static constexpr double kSteps[] = {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0, 500.0, 1000.0};
  double start = extent <= 6.0 ? 0.5 : 1.0;
  if (extent < 1.0) start = extent < 0.5 ? 0.1 : 0.2;
  for (const double s : kSteps) {
    if (s + 1e-12 < start) continue;
    if (s * pixelsPerMetre >= 40.0 * u) return s;
  }
  return kSteps[std::size(kSteps) - 1];
}

struct ValueRange {
  double min = 0.0;
  double max = 1.0;
  bool anyFinite = false;
  bool anyNonFinite = false;
};

ValueRange valueRange(const Grid& grid) {
  ValueRange r;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const float v : grid.data()) {
    if (!std::isfinite(v)) {
      r.anyNonFinite = true;
      continue;
    }
    lo = std::min(lo, static_cast<double>(v));
    hi = std::max(hi, static_cast<double>(v));
    r.anyFinite = true;
  }
  if (r.anyFinite) {
    r.min = lo;
    r.max = hi;
  }
  return r;
}

Colour cellColour(float v, ColorScale scale, const ValueRange& range) {
  if (!std::isfinite(v)) return kBlack;
  if (scale == ColorScale::Probability) return probabilityColour(v);
  const double span = range.max - range.min;
  return utilityColour(span > 0.0 ? (v - range.min) / span : 0.5);
}

// ---------------------------------------------------------------------------------------------
// The parts of the picture.

/// Paints each cell as a filled, axis-aligned rectangle of its size: every pixel whose centre lies
/// in the plot takes the colour of the cell containing that centre (no smoothing).
void paintCells(cairo_surface_t* surface, const PictureLayout& layout, const Grid& grid, ColorScale scale,
                const ValueRange& range) {
  const GridGeometry& g = grid.geometry();
  std::vector<std::uint32_t> colours(g.cellCount());
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) colours[g.linearIndex(ix, iy)] = packRgb(cellColour(grid.at(ix, iy), scale, range));

  const int x0 = std::max(0, static_cast<int>(std::ceil(layout.plotLeft - 0.5)));
  const int x1 = std::min(layout.width, static_cast<int>(std::ceil(layout.plotLeft + layout.plotWidth - 0.5)));
  const int y0 = std::max(0, static_cast<int>(std::ceil(layout.plotTop - 0.5)));
  const int y1 = std::min(layout.height, static_cast<int>(std::ceil(layout.plotTop + layout.plotHeight - 0.5)));
  std::vector<int> column(static_cast<std::size_t>(std::max(0, x1 - x0)));
  for (int px = x0; px < x1; ++px) {
    const double wx = layout.worldMin.x() + (px + 0.5 - layout.plotLeft) / layout.pixelsPerMetre;
    const int ix = static_cast<int>(std::floor((wx - g.origin.x()) / g.resolution));
    column[static_cast<std::size_t>(px - x0)] = std::clamp(ix, 0, g.width - 1);
  }
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  for (int py = y0; py < y1; ++py) {
    const double wy = layout.worldMax.y() - (py + 0.5 - layout.plotTop) / layout.pixelsPerMetre;
    const int iy = std::clamp(static_cast<int>(std::floor((wy - g.origin.y()) / g.resolution)), 0, g.height - 1);
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(py) * stride);
    for (int px = x0; px < x1; ++px) row[px] = colours[g.linearIndex(column[static_cast<std::size_t>(px - x0)], iy)];
  }
  cairo_surface_mark_dirty(surface);
}

void drawIsobars(cairo_t* cr, const PictureLayout& layout, const Grid& grid, const std::vector<float>& levels) {
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (const float level : levels) {
    if (!std::isfinite(level)) continue;
    for (const Isoline& line : isolines(grid, level)) pathPolyline(cr, layout, line.points, line.closed);
    setColour(cr, kBlack);
    cairo_set_line_width(cr, (std::fabs(level - 0.5f) < 1e-6f ? 1.8 : 1.0) * layout.uiScale);
    cairo_stroke(cr);
  }
}

void drawTables(cairo_t* cr, const PictureLayout& layout, const Scene& scene) {
  for (const Table& table : scene.tables) {
    if (!table.pose.isFinite()) continue;
    const Polygon outline = table.worldOutline();
    if (table.covariance) {
      const std::vector<Vector2> grown = grownOutline(outline, *table.covariance, layout.pixelsPerMetre);
      if (!grown.empty()) {
        pathPolyline(cr, layout, grown, true);
        setColour(cr, kTableLine);
        strokeDashed(cr, 1.0, layout.uiScale);
      }
    }
    pathPolyline(cr, layout, outline, true);
    setColour(cr, kTableFill);
    cairo_fill_preserve(cr);
    setColour(cr, kTableLine);
    cairo_set_line_width(cr, 1.5 * layout.uiScale);
    cairo_stroke(cr);
  }
}

// The scene's map under the furniture: occupied cells dark grey, unknown ones light grey, the
// occupancy of scale-mode cells as a grey between, free cells not drawn; one image of the map's
// cells placed by its origin (yaw included) and scaled without smoothing.
void drawMap(cairo_t* cr, const PictureLayout& layout, const Scene& scene) {
  if (!scene.map || !scene.map->cells) return;
  const OccupancyMap& map = *scene.map->cells;
  if (map.width < 1 || map.height < 1 || map.cells.size() != static_cast<std::size_t>(map.width) * map.height) return;
  SurfacePtr image(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, map.width, map.height));
  if (cairo_surface_status(image.get()) != CAIRO_STATUS_SUCCESS) return;  // too large for Cairo: no map drawn
  cairo_surface_flush(image.get());
  unsigned char* data = cairo_image_surface_get_data(image.get());
  const int stride = cairo_image_surface_get_stride(image.get());
  for (int iy = 0; iy < map.height; ++iy) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(map.height - 1 - iy) * stride);
    for (int ix = 0; ix < map.width; ++ix) {
      const int v = map.at(ix, iy);
      // premultiplied ARGB: grey g at opacity a
      double g = 0.0, a = 0.0;
      if (v < 0) {
        g = 0.78, a = 0.55;
      } else if (v > 0) {
        g = 0.45 - 0.25 * v / 100.0, a = 0.35 + 0.65 * v / 100.0;
      }
      const auto c = static_cast<std::uint32_t>(std::lround(255.0 * g * a));
      row[ix] = (static_cast<std::uint32_t>(std::lround(255.0 * a)) << 24) | (c << 16) | (c << 8) | c;
    }
  }
  cairo_surface_mark_dirty(image.get());
  cairo_save(cr);
  // Map pixel (u, v) from its top-left corner to world: origin + R(yaw) (u r, (height - v) r).
  const Vector2 topLeft = map.origin.transformPoint(Vector2(0.0, map.height * map.resolution));
  const Vector2 q = layout.toPixel(topLeft);
  cairo_translate(cr, q.x(), q.y());
  cairo_rotate(cr, -map.origin.yaw);  // the picture's y axis points down
  cairo_scale(cr, map.resolution * layout.pixelsPerMetre, map.resolution * layout.pixelsPerMetre);
  cairo_set_source_surface(cr, image.get(), 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
}

void drawObstacles(cairo_t* cr, const PictureLayout& layout, const Scene& scene) {
  for (const Obstacle& ob : scene.obstacles) {
    if (!ob.pose.isFinite() || !std::isfinite(ob.length) || !std::isfinite(ob.width)) continue;
    const double hl = ob.length / 2.0;
    const double hw = ob.width / 2.0;
    const std::vector<Vector2> corners{ob.pose.transformPoint({-hl, -hw}), ob.pose.transformPoint({hl, -hw}),
                                       ob.pose.transformPoint({hl, hw}), ob.pose.transformPoint({-hl, hw})};
    if (ob.covariance) {
      const std::vector<Vector2> grown = grownOutline(corners, *ob.covariance, layout.pixelsPerMetre);
      if (!grown.empty()) {
        pathPolyline(cr, layout, grown, true);
        setColour(cr, kObstacleLine);
        strokeDashed(cr, 1.0, layout.uiScale);
      }
    }
    pathPolyline(cr, layout, corners, true);
    setColour(cr, kObstacleFill);
    cairo_fill_preserve(cr);
    setColour(cr, kObstacleLine);
    cairo_set_line_width(cr, 1.2 * layout.uiScale);
    cairo_stroke(cr);
  }
}

void drawPolygons(cairo_t* cr, const PictureLayout& layout, const std::vector<std::vector<Vector2>>& polygons) {
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  for (const auto& poly : polygons) pathPolyline(cr, layout, poly, true);
  setColour(cr, kPolygon);
  cairo_set_line_width(cr, 1.0 * layout.uiScale);
  cairo_stroke(cr);
}

void drawFailures(cairo_t* cr, const PictureLayout& layout, const Scene& scene) {
  for (const Vector2& f : scene.failures) {
    if (!finite(f)) continue;
    const Vector2 q = layout.toPixel(f);
    const double u = layout.uiScale;
    const double h = 4.0 * u;
    for (const bool halo : {true, false}) {
      cairo_move_to(cr, q.x() - h, q.y() - h);
      cairo_line_to(cr, q.x() + h, q.y() + h);
      cairo_move_to(cr, q.x() - h, q.y() + h);
      cairo_line_to(cr, q.x() + h, q.y() - h);
      if (halo)
        cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
      else
        setColour(cr, kBlack);
      cairo_set_line_width(cr, (halo ? 3.5 : 1.5) * u);
      cairo_stroke(cr);
    }
  }
}

void drawRobot(cairo_t* cr, const PictureLayout& layout, const Scene& scene, double radius) {
  const RobotEstimate& robot = scene.robot;
  const double s = layout.pixelsPerMetre;
  const double u = layout.uiScale;
  if (!robot.particles.empty()) {
    double wmax = 0.0;
    for (const Particle& p : robot.particles)
      if (std::isfinite(p.weight)) wmax = std::max(wmax, p.weight);
    for (const Particle& p : robot.particles) {
      if (!finite(p.position) || !std::isfinite(p.weight) || p.weight < 0.0) continue;
      const Vector2 q = layout.toPixel(p.position);
      const double r = (1.0 + 2.0 * (wmax > 0.0 ? std::sqrt(p.weight / wmax) : 0.0)) * u;
      cairo_arc(cr, q.x(), q.y(), r, 0.0, 2.0 * kPi);
      setColour(cr, kRobot, 0.7);
      cairo_fill(cr);
    }
  }
  if (!robot.pose.isFinite()) return;
  const Vector2 c = layout.toPixel(robot.pose.translation());
  if (std::isfinite(radius) && radius > 0.0) {
    cairo_arc(cr, c.x(), c.y(), radius * s, 0.0, 2.0 * kPi);  // unfilled: the cells below stay readable
    setColour(cr, kRobot);
    cairo_set_line_width(cr, 1.8 * u);
    cairo_stroke(cr);
    const Vector2 tip = layout.toPixel(robot.pose.translation() + radius * robot.pose.xAxis());
    cairo_move_to(cr, c.x(), c.y());
    cairo_line_to(cr, tip.x(), tip.y());
    cairo_set_line_width(cr, 2.0 * u);
    cairo_stroke(cr);
  }
  const Matrix2 cov = robot.covariance.topLeftCorner<2, 2>();
  const std::vector<Vector2> ellipse = twoSigmaEllipse(robot.pose.translation(), cov, s);
  if (!ellipse.empty()) {
    pathPolyline(cr, layout, ellipse, true);
    setColour(cr, kUncertainty);
    cairo_set_line_width(cr, 1.5 * u);
    cairo_stroke(cr);
  }
  cairo_arc(cr, c.x(), c.y(), 2.0 * u, 0.0, 2.0 * kPi);
  setColour(cr, kRobot);
  cairo_fill(cr);
}

void drawObjects(cairo_t* cr, const PictureLayout& layout, const Scene& scene) {
  const double s = layout.pixelsPerMetre;
  const double u = layout.uiScale;
  const double radius = std::max(kObjectRadius * s, 2.5 * u);  // [px]
  for (const SceneObject& obj : scene.objects) {
    if (!finite(obj.position)) continue;
    const std::vector<Vector2> ellipse =
        twoSigmaEllipse(obj.position, obj.covariance.topLeftCorner<2, 2>(), s);
    if (!ellipse.empty()) {
      pathPolyline(cr, layout, ellipse, true);
      setColour(cr, kUncertainty);
      cairo_set_line_width(cr, 1.2 * u);
      cairo_stroke(cr);
    }
    const Vector2 c = layout.toPixel(obj.position);
    if (obj.yaw && std::isfinite(*obj.yaw)) {
      const Vector2 dir(std::cos(*obj.yaw), std::sin(*obj.yaw));
      const Vector2 a = layout.toPixel(obj.position + kObjectRadius * dir);
      const Vector2 b = layout.toPixel(obj.position + (kObjectRadius + kHandleLength) * dir);
      cairo_move_to(cr, a.x(), a.y());
      cairo_line_to(cr, b.x(), b.y());
      setColour(cr, kBlack);
      cairo_set_line_width(cr, 2.5 * u);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
      cairo_stroke(cr);
    }
    cairo_arc(cr, c.x(), c.y(), radius, 0.0, 2.0 * kPi);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_fill_preserve(cr);
    setColour(cr, kBlack);
    cairo_set_line_width(cr, 1.2 * u);
    cairo_stroke(cr);
    if (!obj.name.empty())
      drawText(cr, obj.name, c.x() + radius + 3.0 * u, c.y() - 3.0 * u, kLabelFont * u, Align::Left, false, true);
  }
}

void drawBest(cairo_t* cr, const PictureLayout& layout, const Vector2& best, double resolution) {
  if (!finite(best)) return;
  const Vector2 c = layout.toPixel(best);
  const double side = std::max(resolution * layout.pixelsPerMetre, kBestMinSide * layout.uiScale);
  const double border = std::max(1.0, std::round(layout.uiScale));
  cairo_rectangle(cr, c.x() - side / 2.0 - border, c.y() - side / 2.0 - border, side + 2.0 * border,
                  side + 2.0 * border);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_fill(cr);
  cairo_rectangle(cr, c.x() - side / 2.0, c.y() - side / 2.0, side, side);
  setColour(cr, kBlack);
  cairo_fill(cr);
}

void drawAxes(cairo_t* cr, const PictureLayout& layout) {
  const double u = layout.uiScale;
  const double left = layout.plotLeft;
  const double top = layout.plotTop;
  const double right = left + layout.plotWidth;
  const double bottom = top + layout.plotHeight;
  cairo_rectangle(cr, left, top, layout.plotWidth, layout.plotHeight);
  setColour(cr, kBlack);
  cairo_set_line_width(cr, 1.0 * u);
  cairo_stroke(cr);

  const Vector2 extent = layout.worldMax - layout.worldMin;
  const double step = axisStep(std::max(extent.x(), extent.y()), layout.pixelsPerMetre, u);
  const int decimals = decimalsFor(step);
  const double eps = 1e-9 * std::max(1.0, std::max(std::fabs(layout.worldMin.maxCoeff()), std::fabs(layout.worldMax.maxCoeff())));
  for (int axis = 0; axis < 2; ++axis) {
    const double lo = layout.worldMin[axis];
    const double hi = layout.worldMax[axis];
    for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1.0) {
      const double v = k * step;
      const std::string label = formatNumber(v, decimals);
      if (axis == 0) {
        const double x = layout.toPixel({v, layout.worldMin.y()}).x();
        cairo_move_to(cr, x, bottom);
        cairo_line_to(cr, x, bottom + 5.0 * u);
        cairo_stroke(cr);
        drawText(cr, label, x, bottom + 18.0 * u, kTickFont * u, Align::Centre);
      } else {
        const double y = layout.toPixel({layout.worldMin.x(), v}).y();
        cairo_move_to(cr, left, y);
        cairo_line_to(cr, left - 5.0 * u, y);
        cairo_stroke(cr);
        drawText(cr, label, left - 8.0 * u, y + 4.0 * u, kTickFont * u, Align::Right);
      }
    }
  }
  drawText(cr, "x [m]", (left + right) / 2.0, bottom + 38.0 * u, kAxisFont * u, Align::Centre);
  cairo_save(cr);
  cairo_translate(cr, 16.0 * u, (top + bottom) / 2.0);
  cairo_rotate(cr, -kPi / 2.0);
  drawText(cr, "y [m]", 0.0, 0.0, kAxisFont * u, Align::Centre);
  cairo_restore(cr);
}

void drawColourBar(cairo_t* cr, const PictureLayout& layout, ColorScale scale, const ValueRange& range,
                   const std::vector<float>& isobars, const std::string& barLabel) {
  const double u = layout.uiScale;
  const double x = layout.plotLeft + layout.plotWidth + kBarGap * u;
  const double barWidth = kBarWidth * u;
  const double top = layout.plotTop;
  const double height = std::max(layout.plotHeight, kMinBarHeight * u);  // readable next to flat grids
  const int rows = std::max(1, static_cast<int>(std::ceil(height)));
  for (int i = 0; i < rows; ++i) {
    const double t = 1.0 - (i + 0.5) / rows;  // top = high
    setColour(cr, scale == ColorScale::Probability ? probabilityColour(t) : utilityColour(t));
    const double y0 = top + height * i / rows;
    const double y1 = top + height * (i + 1) / rows;
    cairo_rectangle(cr, x, y0, barWidth, y1 - y0 + 0.5);
    cairo_fill(cr);
  }
  auto yOf = [&](double t) { return top + (1.0 - t) * height; };
  if (scale == ColorScale::Probability) {
    for (const float level : isobars) {
      if (!(level > 0.0f && level < 1.0f)) continue;
      cairo_move_to(cr, x, yOf(level));
      cairo_line_to(cr, x + barWidth, yOf(level));
      setColour(cr, kBlack);
      cairo_set_line_width(cr, (std::fabs(level - 0.5f) < 1e-6f ? 1.8 : 1.0) * u);
      cairo_stroke(cr);
    }
  }
  cairo_rectangle(cr, x, top, barWidth, height);
  setColour(cr, kBlack);
  cairo_set_line_width(cr, 1.0 * u);
  cairo_stroke(cr);

  std::vector<std::pair<double, std::string>> ticks;  // (t, label)
  std::string name = barLabel.empty() ? (scale == ColorScale::Probability ? "p" : "utility") : barLabel;
  if (scale == ColorScale::Probability) {
    for (int k = 0; k <= 5; ++k) ticks.emplace_back(k / 5.0, formatNumber(k / 5.0, 1));
  } else {
    const double span = range.max - range.min;
    if (range.anyFinite && span > 0.0) {
      const double step = niceStep(span, 4.0);
      const int decimals = decimalsFor(step);
      for (double k = std::ceil(range.min / step - 1e-9); k * step <= range.max + 1e-9 * span; k += 1.0)
        ticks.emplace_back((k * step - range.min) / span, formatNumber(k * step, decimals));
    } else if (range.anyFinite) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.4g", range.min);
      ticks.emplace_back(0.5, buf);
    }
  }
  double labelWidth = 0.0;
  for (const auto& [t, label] : ticks) {
    const double y = yOf(t);
    cairo_move_to(cr, x + barWidth, y);
    cairo_line_to(cr, x + barWidth + 4.0 * u, y);
    setColour(cr, kBlack);
    cairo_set_line_width(cr, 1.0 * u);
    cairo_stroke(cr);
    drawText(cr, label, x + barWidth + 6.0 * u, y + 4.0 * u, kTickFont * u, Align::Left);
    labelWidth = std::max(labelWidth, textWidth(cr, label, kTickFont * u, false));
  }
  cairo_save(cr);
  cairo_translate(cr, std::min(x + barWidth + (6.0 + 14.0) * u + labelWidth, layout.width - 6.0 * u),
                  top + height / 2.0);
  cairo_rotate(cr, -kPi / 2.0);
  drawText(cr, name, 0.0, 0.0, kAxisFont * u, Align::Centre);
  cairo_restore(cr);

  if (range.anyNonFinite) {
    const double y = top + height + 8.0 * u;
    cairo_rectangle(cr, x, y, barWidth, 10.0 * u);
    setColour(cr, kBlack);
    cairo_fill(cr);
    drawText(cr, "-inf", x + barWidth + 6.0 * u, y + 9.0 * u, kTickFont * u, Align::Left);
  }
}

void drawTitle(cairo_t* cr, const PictureLayout& layout, const std::string& title) {
  if (title.empty()) return;
  const double u = layout.uiScale;
  double size = kTitleFont * u;
  const double room = layout.width - 8.0 * u;
  const double w = textWidth(cr, title, size, true);
  if (w > room) size = std::max(8.0, size * room / w);
  drawText(cr, title, layout.width / 2.0, 22.0 * u, size, Align::Centre, true);
}

}  // namespace

// ---------------------------------------------------------------------------------------------

Colour probabilityColour(double p) { return diverging(p, kGreen); }

Colour utilityColour(double t) { return diverging(t, kBlue); }

Vector2 PictureLayout::toPixel(const Vector2& world) const {
  return {plotLeft + (world.x() - worldMin.x()) * pixelsPerMetre,
          plotTop + (worldMax.y() - world.y()) * pixelsPerMetre};
}

PictureLayout pictureLayout(const GridGeometry& geometry, int pixelsPerMetre, bool withTitle) {
  ARPLACE_REQUIRE(pixelsPerMetre > 0, "pixelsPerMetre must be positive");
  ARPLACE_REQUIRE(geometry.width > 0 && geometry.height > 0, "a picture needs a non-empty grid");
  ARPLACE_REQUIRE(std::isfinite(geometry.resolution) && geometry.resolution > 0.0 && geometry.origin.allFinite(),
                  "grid geometry must be finite with a positive resolution");
  PictureLayout layout;
  layout.worldMin = geometry.origin;
  layout.worldMax = geometry.upperCorner();
  const Vector2 extent = layout.worldMax - layout.worldMin;
  ARPLACE_REQUIRE(extent.allFinite(), "grid extent must be finite");
  const double top1 = withTitle ? kMarginTopTitle : kMarginTopPlain;
  // The scale, capped so that the picture fits kMaxPictureSide with margins of ui scale 1.
  double ppm = std::min({static_cast<double>(pixelsPerMetre),
                         (kMaxPictureSide - kMarginLeft - kMarginRight) / extent.x(),
                         (kMaxPictureSide - top1 - kMarginBottom) / extent.y()});
  // Text, lines and margins grow with the plot (1 up to a 600 px plot, at most kMaxUiScale) so that
  // large pictures keep their proportions; then the scale is capped again for the larger margins.
  const double u = std::clamp(std::min(extent.x(), extent.y()) * ppm / kUiReferencePlot, 1.0, kMaxUiScale);
  const double left = kMarginLeft * u;
  const double top = top1 * u;
  const double right = kMarginRight * u;
  const double bottom = kMarginBottom * u;
  ppm = std::min({ppm, (kMaxPictureSide - left - right) / extent.x(), (kMaxPictureSide - top - bottom) / extent.y()});
  layout.uiScale = u;
  layout.pixelsPerMetre = ppm;
  layout.plotLeft = std::round(left);
  layout.plotTop = std::round(top);
  layout.plotWidth = extent.x() * ppm;
  layout.plotHeight = extent.y() * ppm;
  layout.width = std::min(kMaxPictureSide, static_cast<int>(std::ceil(layout.plotLeft + layout.plotWidth + right)));
  layout.height = std::min(kMaxPictureSide, static_cast<int>(std::ceil(
                                                layout.plotTop + std::max(layout.plotHeight, kMinBarHeight * u) + bottom)));
  return layout;
}

std::string renderGridPng(const Grid& grid, ColorScale scale, const Overlay& overlay, int pixelsPerMetre) {
  const PictureLayout layout = pictureLayout(grid.geometry(), pixelsPerMetre, !overlay.title.empty());
  const ValueRange range = valueRange(grid);

  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height));
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
    throw Error(cairoFailure("cannot create the picture surface", cairo_surface_status(surface.get())));
  ContextPtr context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);

  paintCells(surface.get(), layout, grid, scale, range);

  cairo_save(cr);
  cairo_rectangle(cr, layout.plotLeft, layout.plotTop, layout.plotWidth, layout.plotHeight);
  cairo_clip(cr);
  if (scale == ColorScale::Probability) drawIsobars(cr, layout, grid, overlay.isobars);
  if (overlay.scene != nullptr) {
    drawMap(cr, layout, *overlay.scene);
    drawTables(cr, layout, *overlay.scene);
    drawObstacles(cr, layout, *overlay.scene);
  }
  drawPolygons(cr, layout, overlay.polygons);
  if (overlay.scene != nullptr) {
    drawFailures(cr, layout, *overlay.scene);
    drawRobot(cr, layout, *overlay.scene, overlay.robotRadius);
    drawObjects(cr, layout, *overlay.scene);
  }
  if (overlay.best) drawBest(cr, layout, *overlay.best, grid.geometry().resolution);
  cairo_restore(cr);

  drawAxes(cr, layout);
  drawColourBar(cr, layout, scale, range, overlay.isobars, overlay.colourBarLabel);
  drawTitle(cr, layout, overlay.title);

  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS) throw Error(cairoFailure("cannot draw the picture", cairo_status(cr)));
  return encodePng(surface.get(), "the picture");
}

void writeGridPng(const Grid& grid, const std::filesystem::path& path, ColorScale scale, const Overlay& overlay,
                  int pixelsPerMetre) {
  std::string png;
  try {
    png = renderGridPng(grid, scale, overlay, pixelsPerMetre);
  } catch (const PreconditionError&) {
    throw;
  } catch (const Error& e) {
    throw Error(formatError(path.string(), "", e.what()));
  }
  try {
    io::writeFileAtomically(path, png);
  } catch (const Error& e) {
    if (std::string_view(e.what()).find(path.string()) != std::string_view::npos) throw;
    throw Error(formatError(path.string(), "", std::string("cannot write the picture: ") + e.what()));
  }
}

std::array<std::uint8_t, 3> RgbImage::at(int x, int y) const {
  ARPLACE_REQUIRE(x >= 0 && y >= 0 && x < width && y < height, "pixel outside the image");
  const std::size_t i = 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x));
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

RgbImage readPng(const std::filesystem::path& path) {
  SurfacePtr surface(cairo_image_surface_create_from_png(path.c_str()));
  const cairo_status_t status = cairo_surface_status(surface.get());
  if (status != CAIRO_STATUS_SUCCESS) throw Error(formatError(path.string(), "", cairoFailure("cannot read PNG", status)));
  const cairo_format_t format = cairo_image_surface_get_format(surface.get());
  if (format != CAIRO_FORMAT_RGB24 && format != CAIRO_FORMAT_ARGB32)
    throw Error(formatError(path.string(), "", "unsupported PNG pixel format"));
  cairo_surface_flush(surface.get());
  RgbImage image;
  image.width = cairo_image_surface_get_width(surface.get());
  image.height = cairo_image_surface_get_height(surface.get());
  const unsigned char* data = cairo_image_surface_get_data(surface.get());
  const int stride = cairo_image_surface_get_stride(surface.get());
  image.rgb.resize(3 * static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height));
  std::size_t k = 0;
  for (int y = 0; y < image.height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    for (int x = 0; x < image.width; ++x) {
      const std::uint32_t px = row[x];  // premultiplied ARGB = the colour composed over black
      image.rgb[k++] = static_cast<std::uint8_t>((px >> 16) & 0xFFu);
      image.rgb[k++] = static_cast<std::uint8_t>((px >> 8) & 0xFFu);
      image.rgb[k++] = static_cast<std::uint8_t>(px & 0xFFu);
    }
  }
  return image;
}

}  // namespace arplace::render

// Under AddressSanitizer: fontconfig (loaded by Cairo's toy text API) keeps its configuration and
// the font patterns Cairo caches for the life of the process, and LeakSanitizer reports them at
// exit. Only allocations made inside libfontconfig are suppressed; a Cairo surface or context this
// file forgot to destroy is still reported. Compiled only into sanitizer builds.
#if defined(__SANITIZE_ADDRESS__)
#define ARPLACE_RENDER_LSAN_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ARPLACE_RENDER_LSAN_HOOK 1
#endif
#endif
#ifdef ARPLACE_RENDER_LSAN_HOOK
extern "C" const char* __lsan_default_suppressions();  // NOLINT(bugprone-reserved-identifier): the sanitizer's hook
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
// Without this LeakSanitizer prints its "Suppressions used" table to stderr at every exit that
// matched the suppression, and command-line tests that expect a quiet stderr would see it.
extern "C" const char* __lsan_default_options();  // NOLINT(bugprone-reserved-identifier): the sanitizer's hook
extern "C" const char* __lsan_default_options() { return "print_suppressions=0"; }
#endif
