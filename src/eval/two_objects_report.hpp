#pragma once
/// @file two_objects_report.hpp
/// Internal to the eval module: the two-object study's summary rows and charts, used by report.cpp.

#include "arplace/eval/two_objects.hpp"
#include "arplace/render/bar_chart.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace arplace {

/// The "two_objects" rows of summary.json (report.hpp evaluationSummaryJson).
nlohmann::json twoObjectsRows(const TwoObjectsResults& results);

/// two_objects_time.png and two_objects_success.png: per distance (and "all") the four strategies.
std::vector<std::pair<std::string, render::BarChart>> twoObjectsCharts(const TwoObjectsResults& results);

}  // namespace arplace
