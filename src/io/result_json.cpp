#include "arplace/io/result_json.hpp"

#include "arplace/io/atomic_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>

namespace arplace::io {
namespace {

using nlohmann::json;

json sourceJson(const ArplaceSource& s, bool found) {
  if (!found) return {{"arm", nullptr}, {"edge", nullptr}, {"grasp", nullptr}, {"table", nullptr}, {"type", nullptr}};
  return {{"arm", std::string(toString(s.arm))}, {"edge", s.edge}, {"grasp", s.grasp}, {"table", s.table}, {"type", s.type}};
}

// A number, or null when it is not finite (-inf utility, +inf travel time, NaN yaw).
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json choiceJson(const PlaceChoice& c) {
  if (!c.found)
    return {{"found", false}, {"x", nullptr}, {"y", nullptr}, {"yaw", nullptr}, {"p", nullptr},
            {"utility", nullptr}, {"travel_s", nullptr}, {"energy_j", nullptr}};
  return {{"found", true},          {"x", c.x},          {"y", c.y},
          {"yaw", number(c.yaw)},   {"p", c.p},          {"utility", number(c.utility)},
          {"travel_s", number(c.seconds)}, {"energy_j", number(c.joules)}};
}

json armsJson(const std::vector<Arm>& arms) {
  json a = json::array();
  for (const Arm arm : arms) a.push_back(std::string(toString(arm)));
  return a;
}

json plansJson(const TwoObjectPlans& plans) {
  json rows = json::array();
  for (const PlanEvaluation& e : plans.plans) {
    json steps = json::array();
    for (const PlanStep& s : e.steps) {
      json objects = json::array();
      for (const int k : s.objects) objects.push_back(plans.objects[static_cast<std::size_t>(k)]);
      json ps = json::array();
      for (const double v : s.p) ps.push_back(v);
      steps.push_back({{"action", std::string(toString(s.kind))},
                       {"objects", objects},
                       {"arms", armsJson(s.arms)},
                       {"p", ps},
                       {"x", s.place.x},
                       {"y", s.place.y},
                       {"yaw", number(s.place.yaw)},
                       {"utility", number(s.utility)},
                       {"drive_s", number(s.driveSeconds)},
                       {"manipulation_s", s.manipulationSeconds}});
    }
    const bool f = e.feasible;
    rows.push_back({{"plan", std::string(toString(e.kind))},
                    {"description", describePlan(e.kind, plans.objects[0], plans.objects[1])},
                    {"feasible", f},
                    {"note", e.note},
                    {"p", {e.p[0], e.p[1]}},
                    {"arms", f ? armsJson({e.arm[0], e.arm[1]}) : json(nullptr)},
                    {"drive_s", number(e.driveSeconds)},
                    {"manipulation_s", e.manipulationSeconds},
                    {"seconds", number(e.seconds)},
                    {"energy_j", number(e.joules)},
                    {"utility", number(e.utility)},
                    {"steps", steps}});
  }
  return rows;
}

json planChoiceJson(const TwoObjectPlans& plans) {
  const auto kind = [](const std::optional<PlanKind>& k) { return k ? json(std::string(toString(*k))) : json(nullptr); };
  return {{"by_utility", kind(plans.best)},
          {"by_threshold", kind(plans.byThreshold)},
          {"two_object_p", plans.twoObjectP},
          {"threshold", plans.threshold},
          {"dijkstra_runs", plans.dijkstraRuns}};
}

// A place with its travel time and energy (null when the utility is unknown: byUtility not found).
json placeJson(double x, double y, double yaw, double p, bool found, const PlaceChoice& byUtility) {
  const bool withTravel = found && byUtility.found;
  return {{"found", found},
          {"x", found ? json(x) : json(nullptr)},
          {"y", found ? json(y) : json(nullptr)},
          {"yaw", found ? number(yaw) : json(nullptr)},
          {"p", found ? json(p) : json(nullptr)},
          {"utility", withTravel ? number(byUtility.utility) : json(nullptr)},
          {"travel_s", withTravel ? number(byUtility.seconds) : json(nullptr)},
          {"energy_j", withTravel ? number(byUtility.joules) : json(nullptr)}};
}

json countersJson(const SessionCounters& c) {
  return {{"object_arplaces", c.objectArplaces}, {"occupancy", c.occupancy}, {"static_map", c.staticMap},
          {"repeller", c.repeller},              {"combined", c.combined},   {"two_object", c.twoObject},
          {"pair_combined", c.pairCombined},     {"blocked", c.blocked},     {"travel_time", c.travelTime},
          {"utility", c.utility},                {"plan_inputs", c.planInputs}, {"plans", c.plans}};
}

}  // namespace

std::string sessionResultToJson(const SessionResult& r) {
  json objects = json::array();
  for (const SessionObjectPlace& o : r.objects) {
    json best = placeJson(o.best.x, o.best.y, o.best.yaw, o.best.p, o.best.found, o.byUtility);
    const json source = sourceJson(o.source, o.best.found);  // kept: items() does not own it
    for (const auto& [k, v] : source.items()) best[k] = v;
    objects.push_back({{"object", o.object},
                       {"best", best},
                       {"best_by_utility", choiceJson(o.byUtility)},
                       {"best_by_probability", choiceJson(o.byProbability)},
                       {"p_max", o.pMax},
                       {"p_basic_max", o.basicMax}});
  }
  json out = {{"objects", objects}};
  if (r.pair) {
    const SessionPairPlace& pr = *r.pair;
    const TwoObjectBest& b = pr.best;
    json best = placeJson(b.x, b.y, b.yaw, b.p, b.found, pr.byUtility);
    best["scheme"] = b.found ? json(std::string(toString(pr.scheme))) : json(nullptr);
    json parts = json::array();
    const std::pair<const std::string*, const ArplaceSource*> sides[2] = {{&pr.first, &pr.firstSource},
                                                                         {&pr.second, &pr.secondSource}};
    const double factors[2] = {pr.pFirst, pr.pSecond};
    const double alone[2] = {pr.firstAloneMax, pr.secondAloneMax};
    for (int k = 0; k < 2; ++k) {
      json j = sourceJson(*sides[k].second, b.found);
      j["object"] = *sides[k].first;
      j["p"] = factors[k];
      j["p_single_max"] = alone[k];
      parts.push_back(j);
    }
    best["objects"] = parts;
    out["pair"] = {{"objects", {pr.first, pr.second}},
                   {"best", best},
                   {"best_by_utility", choiceJson(pr.byUtility)},
                   {"best_by_probability", choiceJson(pr.byProbability)},
                   {"p_max", pr.pMax},
                   {"p_basic_max", pr.basicMax}};
  } else {
    out["pair"] = nullptr;
  }
  if (r.plans) {
    out["plans"] = plansJson(*r.plans);
    out["plan_choice"] = planChoiceJson(*r.plans);
  } else {
    out["plans"] = nullptr;
    out["plan_choice"] = nullptr;
  }
  out["recomputed"] = countersJson(r.recomputed);
  out["states_settled"] = r.statesSettled;
  out["refresh_ms"] = r.refreshMs;
  json timing = json::object();
  for (const auto& [k, v] : r.stageMs) timing[k] = v;
  out["stage_ms"] = timing;
  return out.dump(2) + "\n";
}

std::string queryReportToJson(const QueryReport& r) {
  json best = {{"x", r.best.x}, {"y", r.best.y}, {"yaw", r.best.yaw}, {"p", r.best.p}, {"found", r.best.found}};
  best["utility"] = r.utility ? json(*r.utility) : json(nullptr);
  const json source = sourceJson(r.best.source, r.best.found);
  for (const auto& [k, v] : source.items()) best[k] = v;
  best["scheme"] = r.scheme.empty() ? json(nullptr) : json(r.scheme);
  const bool withTravel = r.best.found && r.byUtility.found;
  best["travel_s"] = withTravel ? number(r.byUtility.seconds) : json(nullptr);
  best["energy_j"] = withTravel ? number(r.byUtility.joules) : json(nullptr);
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
  out["u_star"] = r.utility ? json(*r.utility) : json(nullptr);
  out["best_by_utility"] = choiceJson(r.byUtility);
  out["best_by_probability"] = choiceJson(r.byProbability);
  out["weights"] = {{"w_success", r.weights.wSuccess},
                    {"w_time", r.weights.wTime},
                    {"w_energy", r.weights.wEnergy},
                    {"manipulation_s", r.weights.manipulationSeconds},
                    {"two_object_threshold", r.weights.twoObjectThreshold}};
  if (r.plans) {
    out["plans"] = plansJson(*r.plans);
    out["plan_choice"] = planChoiceJson(*r.plans);
  }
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
