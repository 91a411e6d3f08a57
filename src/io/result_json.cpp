#include "arplace/io/result_json.hpp"

#include "arplace/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <iostream>

namespace arplace::io {
namespace {

using nlohmann::json;

json sourceJson(const ArplaceSource& s, bool found) {
  if (!found) return {{"arm", nullptr}, {"edge", nullptr}, {"grasp", nullptr}, {"table", nullptr}, {"type", nullptr}};
  return {{"arm", std::string(toString(s.arm))}, {"edge", s.edge}, {"grasp", s.grasp}, {"table", s.table}, {"type", s.type}};
}

}  // namespace

std::string queryReportToJson(const QueryReport& r) {
  json best = {{"x", r.best.x}, {"y", r.best.y}, {"yaw", r.best.yaw}, {"p", r.best.p}, {"found", r.best.found}};
  best["utility"] = r.utility ? json(*r.utility) : json(nullptr);
  const json source = sourceJson(r.best.source, r.best.found);
  for (const auto& [k, v] : source.items()) best[k] = v;
  best["scheme"] = r.scheme.empty() ? json(nullptr) : json(r.scheme);
  if (!r.parts.empty()) {
    // Two objects: `arm`, `edge`, `grasp`, ... above are the first object's; both are here.
    json parts = json::array();
    for (const TwoObjectPart& part : r.parts) {
      json j = sourceJson(part.source, r.best.found);
      j["object"] = part.object;
      j["p"] = part.p;
      j["p_single_max"] = part.pSingleMax;
      parts.push_back(j);
    }
    best["objects"] = parts;
  }
  json out = {{"object", r.object}, {"best", best}, {"p_max", r.pMax}, {"diagnosis", r.diagnosis}};
  out["objects"] = r.objects.empty() ? json::array({r.object}) : json(r.objects);
  if (!r.utilityNote.empty()) out["utility_note"] = r.utilityNote;
  const Diagnosis& d = r.diagnosisDetail;
  out["diagnosis_detail"] = {{"verdict", r.diagnosis},
                             {"p_star", d.pStar},
                             {"recomputed", d.recomputed},
                             {"p_object_reduced", d.pObjectReduced},
                             {"p_robot_reduced", d.pRobotReduced}};
  out["obstacles"] = {{"shapes", r.obstacles.shapes},
                      {"robot_radius", r.obstacles.robotRadius},
                      {"p_occupied_at_best", r.obstacles.occupiedAtBest},
                      {"p_basic_at_best", r.obstacles.basicAtBest},
                      {"p_basic_max", r.obstacles.basicMax}};
  json failures = json::array();
  for (const Vector2& f : r.repeller.failures) failures.push_back({f.x(), f.y()});
  out["repeller"] = {{"radius", r.repeller.radius}, {"failures", failures}, {"factor_at_best", r.repeller.factorAtBest}};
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
