#include "arplace/render/bar_chart.hpp"

#include "arplace/error.hpp"
#include "arplace/io/atomic_file.hpp"

#include <cairo.h>

#include "cairo_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace arplace::render {
namespace {

using namespace cairo_support;

struct Layout {
  double left = 0, top = 0, width = 0, height = 0;  // plot rectangle [px]
  double groupWidth = 0, barWidth = 0;
  double legendTop = 0;
};

void check(const BarChart& c, int width, int height) {
  ARPLACE_REQUIRE(!c.groups.empty(), "a bar chart needs at least one group");
  ARPLACE_REQUIRE(!c.series.empty(), "a bar chart needs at least one series");
  for (const BarSeries& s : c.series) {
    ARPLACE_REQUIRE(s.values.size() == c.groups.size(), "one value per group in every series");
    ARPLACE_REQUIRE((s.low.empty() && s.high.empty()) ||
                        (s.low.size() == c.groups.size() && s.high.size() == c.groups.size()),
                    "error bars: none, or one low and one high per group");
  }
  ARPLACE_REQUIRE(c.groupNotes.empty() || c.groupNotes.size() == c.groups.size(), "notes: none or one per group");
  ARPLACE_REQUIRE(std::isfinite(c.yMin) && std::isfinite(c.yMax) && c.yMax > c.yMin, "yMax > yMin, both finite");
  ARPLACE_REQUIRE(width >= 200 && height >= 150 && width <= 4000 && height <= 4000, "picture size in [200 x 150, 4000 x 4000]");
}

Layout layout(const BarChart& c, int width, int height) {
  Layout l;
  const double w = width, h = height;
  l.left = 70.0;
  l.top = c.title.empty() ? 30.0 : 60.0;
  const double legendHeight = 26.0;
  const double bottom = 62.0 + legendHeight;
  l.width = w - l.left - 20.0;
  l.height = h - l.top - bottom;
  l.legendTop = h - legendHeight - 6.0;
  l.groupWidth = l.width / static_cast<double>(c.groups.size());
  l.barWidth = 0.8 * l.groupWidth / static_cast<double>(c.series.size());
  return l;
}

double yPixel(const BarChart& c, const Layout& l, double v) {
  const double t = std::clamp((v - c.yMin) / (c.yMax - c.yMin), 0.0, 1.0);
  return l.top + l.height * (1.0 - t);
}

void text(cairo_t* cr, const std::string& s, double x, double y, double size, double anchor = 0.0, bool bold = false) {
  chartText(cr, s, x, y, size, anchor, bold);
}

}  // namespace

std::vector<std::vector<BarRect>> barRects(const BarChart& chart, int width, int height) {
  check(chart, width, height);
  const Layout l = layout(chart, width, height);
  std::vector<std::vector<BarRect>> out(chart.groups.size(), std::vector<BarRect>(chart.series.size()));
  const double base = yPixel(chart, l, std::max(chart.yMin, 0.0));
  for (std::size_t g = 0; g < chart.groups.size(); ++g)
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      BarRect& r = out[g][s];
      r.left = l.left + static_cast<double>(g) * l.groupWidth + 0.1 * l.groupWidth + static_cast<double>(s) * l.barWidth;
      r.width = l.barWidth;
      const double v = chart.series[s].values[g];
      if (!std::isfinite(v)) {
        r.top = base;
        continue;
      }
      const double y = yPixel(chart, l, v);
      r.top = std::min(y, base);
      r.height = std::fabs(base - y);
    }
  return out;
}

std::string renderBarChartPng(const BarChart& chart, int width, int height) {
  check(chart, width, height);
  const Layout l = layout(chart, width, height);
  const std::vector<std::vector<BarRect>> rects = barRects(chart, width, height);
  std::unique_ptr<cairo_surface_t, SurfaceDeleter> surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height));
  std::unique_ptr<cairo_t, ContextDeleter> context(cairo_create(surface.get()));
  cairo_t* cr = context.get();
  if (cairo_status(cr) != CAIRO_STATUS_SUCCESS)
    throw Error(std::string("cannot create the bar chart: ") + cairo_status_to_string(cairo_status(cr)));
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);

  // Grid lines and y ticks.
  const double span = chart.yMax - chart.yMin;
  // 1, 2 or 5 times a power of ten, at most 10 intervals.
  const double decade = std::pow(10.0, std::floor(std::log10(span / 10.0)));
  double step = 10.0 * decade;
  for (double m : {1.0, 2.0, 5.0})
    if (span / (m * decade) <= 10.0 + 1e-9) {
      step = m * decade;
      break;
    }
  cairo_set_line_width(cr, 1.0);
  for (double v = std::ceil(chart.yMin / step - 1e-9) * step; v <= chart.yMax + 1e-9 * step; v += step) {
    const double y = std::round(yPixel(chart, l, v)) + 0.5;
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, l.left, y);
    cairo_line_to(cr, l.left + l.width, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, tickLabel(v, step), l.left - 8.0, y + 4.0, 12.0, 1.0);
  }

  // Bars and error bars.
  for (std::size_t g = 0; g < chart.groups.size(); ++g) {
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const BarSeries& series = chart.series[s];
      const BarRect& r = rects[g][s];
      if (std::isfinite(series.values[g])) {
        cairo_set_source_rgb(cr, series.colour.r, series.colour.g, series.colour.b);
        cairo_rectangle(cr, r.left + 1.0, r.top, r.width - 2.0, r.height);
        cairo_fill(cr);
      }
      if (!series.low.empty() && std::isfinite(series.low[g]) && std::isfinite(series.high[g])) {
        const double x = r.left + 0.5 * r.width;
        const double y0 = yPixel(chart, l, series.low[g]), y1 = yPixel(chart, l, series.high[g]);
        const double cap = std::min(6.0, 0.25 * r.width);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_set_line_width(cr, 1.5);
        cairo_move_to(cr, x, y0);
        cairo_line_to(cr, x, y1);
        cairo_move_to(cr, x - cap, y0);
        cairo_line_to(cr, x + cap, y0);
        cairo_move_to(cr, x - cap, y1);
        cairo_line_to(cr, x + cap, y1);
        cairo_stroke(cr);
      }
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    const double centre = l.left + (static_cast<double>(g) + 0.5) * l.groupWidth;
    text(cr, chart.groups[g], centre, l.top + l.height + 18.0, 12.0, 0.5);
    if (!chart.groupNotes.empty() && !chart.groupNotes[g].empty())
      text(cr, chart.groupNotes[g], centre, l.top - 6.0, 11.0, 0.5);
  }

  // Axes, labels, title, legend.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, l.left + 0.5, l.top + 0.5, l.width, l.height);
  cairo_stroke(cr);
  if (!chart.title.empty()) text(cr, chart.title, 0.5 * width, 24.0, 16.0, 0.5, true);
  if (!chart.xLabel.empty()) text(cr, chart.xLabel, l.left + 0.5 * l.width, l.top + l.height + 40.0, 13.0, 0.5);
  if (!chart.yLabel.empty()) {
    cairo_save(cr);
    cairo_translate(cr, 18.0, l.top + 0.5 * l.height);
    cairo_rotate(cr, -kPi / 2.0);
    text(cr, chart.yLabel, 0.0, 0.0, 13.0, 0.5);
    cairo_restore(cr);
  }
  double x = l.left;
  for (const BarSeries& s : chart.series) {
    cairo_set_source_rgb(cr, s.colour.r, s.colour.g, s.colour.b);
    cairo_rectangle(cr, x, l.legendTop, 14.0, 14.0);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, s.name, x + 20.0, l.legendTop + 12.0, 12.0);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, s.name.c_str(), &ext);
    x += 40.0 + ext.x_advance;
  }

  cairo_surface_flush(surface.get());
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface.get(), appendToString, &png);
  if (status != CAIRO_STATUS_SUCCESS) throw Error(std::string("cannot encode the bar chart as PNG: ") + cairo_status_to_string(status));
  return png;
}

void writeBarChartPng(const BarChart& chart, const std::filesystem::path& path, int width, int height) {
  io::writeFileAtomically(path, renderBarChartPng(chart, width, height));
}

}  // namespace arplace::render
