#pragma once
/// @file bar_chart.hpp
/// Grouped bar charts with error bars and a note above each group, like the success-ratio plots of
/// dissertation Fig. 4.30 (groups: uncertainty levels; bars: strategies; error bars: confidence
/// intervals; notes: p-values). White background, y axis with ticks and a light grid, a legend.

#include "arplace/render/png.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace arplace::render {

/// One bar per group.
struct BarSeries {
  std::string name;                 ///< legend entry
  Colour colour;
  std::vector<double> values;       ///< one per group; NaN: no bar
  std::vector<double> low, high;    ///< error bar ends per group (both empty: no error bars)
};

struct BarChart {
  std::string title;
  std::string xLabel;
  std::string yLabel;
  std::vector<std::string> groups;      ///< x labels, one per group
  std::vector<BarSeries> series;
  std::vector<std::string> groupNotes;  ///< text above each group (empty, or one per group)
  double yMin = 0.0;
  double yMax = 1.0;
};

/// A bar's rectangle in pixels (x right, y down).
struct BarRect {
  double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
};

/// Where renderBarChartPng draws each bar: [group][series]; a NaN value gives a zero-height rect.
/// @throws PreconditionError for an invalid chart (see renderBarChartPng)
std::vector<std::vector<BarRect>> barRects(const BarChart& chart, int width = 960, int height = 540);

/// The chart as PNG bytes. @throws PreconditionError if there are no groups or series, a series'
/// values (or its error bars) do not have one entry per group, notes are neither empty nor one per
/// group, yMax <= yMin, or the size is below 200 x 150 px or above 4000 px;
/// arplace::Error if Cairo cannot render or encode it
std::string renderBarChartPng(const BarChart& chart, int width = 960, int height = 540);

/// Writes renderBarChartPng atomically. @throws arplace::Error naming the path if it cannot be written
void writeBarChartPng(const BarChart& chart, const std::filesystem::path& path, int width = 960, int height = 540);

}  // namespace arplace::render
