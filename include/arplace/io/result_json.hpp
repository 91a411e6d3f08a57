#pragma once
/// @file result_json.hpp
/// JSON of query results (docs/design.md §6 `query --json`).

#include "arplace/pipeline/report.hpp"
#include "arplace/pipeline/session.hpp"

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
///
/// Utility (issue 6, docs/utility.md): `best` also has "travel_s" and "energy_j" (null without
/// utility); "u_star" (= best.utility); "best_by_utility" and "best_by_probability", each {"found",
/// "x", "y", "yaw", "p", "utility", "travel_s", "energy_j"}; "weights": {"w_success", "w_time",
/// "w_energy", "manipulation_s", "two_object_threshold"}. With plans: "plans": [{"plan": "A".."E",
/// "description", "feasible", "note", "p": [p_obj1, p_obj2], "arms": [arm_obj1, arm_obj2] | null,
/// "drive_s", "manipulation_s", "seconds", "energy_j", "utility", "steps": [{"action": "grasp" |
/// "grasp_both" | "put" | "put_both", "objects", "arms", "p", "x", "y", "yaw", "utility", "drive_s",
/// "manipulation_s"}, ...]}, ...] and "plan_choice": {"by_utility", "by_threshold", "two_object_p",
/// "threshold", "dijkstra_runs"}. Numbers that are not finite (-inf utility, +inf travel time,
/// NaN yaw) are null.
std::string queryReportToJson(const QueryReport& report);
/// Writes it atomically ("-" writes to stdout).
void saveQueryReport(const QueryReport& report, const std::filesystem::path& path);

/// JSON of a session's result (pipeline/session.hpp), with the keys of the query JSON where they
/// mean the same: {"objects": [{"object", "best": {"found", "x", "y", "yaw", "p", "utility",
/// "travel_s", "energy_j", "arm", "edge", "grasp", "table", "type"}, "best_by_utility",
/// "best_by_probability", "p_max", "p_basic_max"}, ...] (scene order), "pair": null | {"objects":
/// [A, B], "best": {... as above without the source, "scheme", "objects": [{"object", "arm", "edge",
/// "grasp", "table", "type", "p", "p_single_max"}, x2]}, "best_by_utility", "best_by_probability",
/// "p_max", "p_basic_max"}, "plans": null | [...] and "plan_choice": null | {...} (as the query's),
/// "recomputed": {"object_arplaces", "occupancy", "static_map", "repeller", "combined",
/// "two_object", "pair_combined", "blocked", "travel_time", "utility", "plan_inputs", "plans"} (the
/// stages this refresh recomputed, SessionCounters), "states_settled", "refresh_ms", "stage_ms":
/// {...}}. Numbers that are not finite are null; a place that is not found has null coordinates.
std::string sessionResultToJson(const SessionResult& result);

}  // namespace arplace::io
