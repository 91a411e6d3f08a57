#include "arplace/io/result_json.hpp"

#include "arplace/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace arplace::io {

std::string queryReportToJson(const QueryReport& r) {
  using nlohmann::json;
  json best = {{"x", r.best.x}, {"y", r.best.y}, {"yaw", r.best.yaw}, {"p", r.best.p}, {"found", r.best.found}};
  best["utility"] = r.utility ? json(*r.utility) : json(nullptr);
  if (r.best.found) {
    best["arm"] = std::string(toString(r.best.source.arm));
    best["edge"] = r.best.source.edge;
    best["grasp"] = r.best.source.grasp;
    best["table"] = r.best.source.table;
    best["type"] = r.best.source.type;
  } else {
    for (const char* k : {"arm", "edge", "grasp", "table", "type"}) best[k] = nullptr;
  }
  best["scheme"] = r.scheme.empty() ? json(nullptr) : json(r.scheme);
  json out = {{"object", r.object}, {"best", best}, {"p_max", r.pMax}, {"diagnosis", r.diagnosis}};
  if (!r.utilityNote.empty()) out["utility_note"] = r.utilityNote;
  json timing = json::object();
  for (const auto& [k, v] : r.timingMs) timing[k] = v;
  out["timing_ms"] = timing;
  out["grid"] = {{"origin", {r.grid.origin.x(), r.grid.origin.y()}},
                 {"resolution", r.grid.resolution},
                 {"width", r.grid.width},
                 {"height", r.grid.height}};
  out["edges_computed"] = r.edgesComputed;
  return out.dump(2) + "\n";
}

void saveQueryReport(const QueryReport& report, const std::filesystem::path& path) {
  const std::string text = queryReportToJson(report);
  if (path == "-") {
    std::cout << text;
    return;
  }
  writeFileAtomically(path, text);
}

}  // namespace arplace::io
