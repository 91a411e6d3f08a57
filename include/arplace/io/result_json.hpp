#pragma once
/// @file result_json.hpp
/// JSON of query results (DESIGN.md §6 `query --json`).

#include "arplace/place/report.hpp"

#include <filesystem>
#include <string>

namespace arplace::io {

/// {"object", "best": {"x", "y", "yaw", "p", "utility", "arm", "edge", "grasp", "scheme", "table",
/// "type", "found"}, "p_max", "diagnosis", "timing_ms": {...}, "grid": {...}, "edges_computed"}.
std::string queryReportToJson(const QueryReport& report);
/// Writes it atomically ("-" writes to stdout).
void saveQueryReport(const QueryReport& report, const std::filesystem::path& path);

}  // namespace arplace::io
