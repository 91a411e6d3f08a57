#pragma once
/// @file line_chart.hpp
/// Line charts: one polyline with markers per series, an optional shaded band (e.g. the range over
/// seeds), linear or logarithmic x axis, like the learning curves of dissertation Fig. 3.18 right
/// (quality of the GSM against the number of experiments). White background, ticks and a light
/// grid, a legend below the plot; the conventions of bar_chart.hpp.

#include "arplace/render/png.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace arplace::render {

/// One curve. Points with a non-finite x or y are left out and break the line (a gap).
struct LineSeries {
  std::string name;               ///< legend entry
  Colour colour;
  std::vector<double> x, y;       ///< equal lengths
  std::vector<double> low, high;  ///< band per point (both empty: no band); non-finite: no band there
  bool markers = true;            ///< a filled circle at every point
  bool dashed = false;            ///< dashed line (e.g. a reference level)
};

struct LineChart {
  std::string title;
  std::string xLabel;
  std::string yLabel;
  std::vector<LineSeries> series;
  bool logX = false;              ///< logarithmic x axis (xMin > 0); ticks at 1, 2, 5 x 10^k
  double xMin = 0.0, xMax = 1.0;
  double yMin = 0.0, yMax = 1.0;
  std::string note;               ///< a line of small text under the legend (empty: none)
};

/// Where renderLineChartPng draws the data point (x, y): pixel coordinates (x right, y down) of a
/// chart of width x height pixels; values outside the axis ranges are clamped to the plot's border.
/// @throws PreconditionError for an invalid chart (see renderLineChartPng)
Vector2 linePoint(const LineChart& chart, double x, double y, int width = 960, int height = 540);

/// The chart as PNG bytes. @throws PreconditionError if there are no series, a series' x and y
/// (or its band) differ in length, the axis ranges are not finite with max > min (and xMin > 0 for
/// a log axis), or the size is below 200 x 150 px or above 4000 px; arplace::Error if Cairo
/// cannot render or encode it
std::string renderLineChartPng(const LineChart& chart, int width = 960, int height = 540);

/// Writes renderLineChartPng atomically. @throws arplace::Error naming the path if it cannot be written
void writeLineChartPng(const LineChart& chart, const std::filesystem::path& path, int width = 960, int height = 540);

}  // namespace arplace::render
