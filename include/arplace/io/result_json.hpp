#pragma once
/// @file result_json.hpp
/// JSON of query results (DESIGN.md §6 `query --json`).

#include "arplace/place/report.hpp"

#include <filesystem>
#include <string>

namespace arplace::io {

/// {"object", "objects", "best": {"x", "y", "yaw", "p", "utility", "arm", "edge", "grasp", "scheme",
/// "table", "type", "found"[, "objects": [{"object", "arm", "edge", "grasp", "table", "type", "p",
/// "p_single_max"}, ...] for two objects]}, "p_max", "diagnosis", "diagnosis_detail": {"verdict",
/// "p_star", "recomputed", "p_object_reduced", "p_robot_reduced"}, "obstacles": {"shapes",
/// "robot_radius", "p_occupied_at_best", "p_basic_at_best", "p_basic_max"}, "repeller": {"radius",
/// "failures", "factor_at_best"}, "timing_ms": {...}, "grid": {...}, "edges_computed"}.
/// For two objects `best.arm`, `edge`, ... are those of the first object, `best.scheme` is RL or LR
/// and `objects` gives each object's grasp; for one object `scheme` is null.
std::string queryReportToJson(const QueryReport& report);
/// Writes it atomically ("-" writes to stdout).
void saveQueryReport(const QueryReport& report, const std::filesystem::path& path);

}  // namespace arplace::io
