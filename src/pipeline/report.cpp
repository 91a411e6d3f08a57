#include "arplace/pipeline/report.hpp"

#include "arplace/base/clock.hpp"
#include "arplace/base/error.hpp"
#include "arplace/pipeline/session.hpp"

#include <optional>

namespace arplace {
namespace {

// The objects of a query, checked: one or two distinct names of the scene, plans only for two.
void checkQuery(const Scene& scene, const std::vector<std::string>& objects, const AnswerOptions& options) {
  if (objects.empty() || objects.size() > 2)
    throw InvalidInput("query", "objects", "one or two object names expected, got " + std::to_string(objects.size()));
  if (objects.size() == 2 && objects[0] == objects[1])
    throw InvalidInput("query", "objects", "the two objects must differ ('" + objects[0] + "' twice)");
  for (const std::string& name : objects)
    if (scene.findObject(name) == nullptr) throw InvalidInput(scene.source, "objects", "no object named '" + name + "'");
  if (options.plans) {
    if (objects.size() != 2) throw InvalidInput("query", "plans", "plans need two objects (--objects A,B)");
    if (!scene.putDown)
      throw InvalidInput(scene.source, "put_down", "plans need a put-down pose (put_down: [x, y, yaw]), the scene has none");
  }
}

// The scene of the query: the queried objects only (in the query's order), so that the other
// objects of the scene neither cost time nor need models. Their Monte-Carlo streams are seeded by
// the scene seed and their names, so this changes no result.
Scene queriedScene(const Scene& scene, const std::vector<std::string>& objects) {
  Scene q = scene;
  q.objects.clear();
  for (const std::string& name : objects) q.objects.push_back(*scene.findObject(name));
  return q;
}

// The session that answers the query: one object as its place or the two as its pair.
SessionOptions sessionOptionsFor(const std::vector<std::string>& objects, const GridGeometry& world,
                                 const AnswerOptions& options, bool keepLayers) {
  SessionOptions s;
  s.world = world;
  s.obstacles = options.obstacles;
  s.repeller = options.repeller;
  s.obstacleOptions = options.obstacleOptions;
  s.repellerOptions = options.repellerOptions;
  s.motion = options.motion;
  s.energy = options.energy;
  s.twoObjects = objects.size() == 2;
  if (s.twoObjects) s.pair = objects;
  s.places = objects.size() == 2 ? std::vector<std::string>{} : objects;
  s.utility = options.utility;
  s.plans = options.plans;
  s.keepLayers = keepLayers;
  s.completeTravel = options.completeTravel;
  return s;
}

// Max over the facing directions of one arm's grids.
Grid armMax(const ObjectArplace& a, Arm arm) {
  Grid g(a.probability.geometry(), 0.0f);
  for (const ArmDirectionGrid& d : a.armGrids)
    if (d.arm == arm) maxInto(g, d.probability);
  return g;
}

Grid unoccupied(const Grid& occupancy) {
  Grid g = occupancy;
  for (float& v : g.data()) v = 1.0f - v;
  return g;
}

// The timings of the report: the ARPlaces' own steps, then the session's stages.
std::map<std::string, double> queryTimings(const Session& session, const SessionResult& r,
                                           const std::vector<std::string>& objects) {
  std::map<std::string, double> t;
  for (const char* step : {"reconstruct", "sum", "kernel", "condition", "resample", "merge", "arplace"}) t[step] = 0.0;
  for (const std::string& name : objects)
    for (const auto& [k, v] : session.objectArplace(name).timingMs) t[k == "overall" ? "arplace" : k] += v;
  for (const char* stage : {"obstacles", "repeller"}) t[stage] = r.stageMs.at(stage);
  if (objects.size() == 2) t["two_objects"] = r.stageMs.at("two_objects");
  if (session.travelField() != nullptr)
    for (const char* stage : {"travel_time", "utility"}) t[stage] = r.stageMs.at(stage);
  if (r.plans) t["plans"] = r.stageMs.at("plans");
  t["overall"] = r.refreshMs;
  return t;
}

void fillOneObject(const SessionResult& r, QueryReport& report) {
  const SessionObjectPlace& place = r.objects.at(0);
  report.best = place.best;
  report.byUtility = place.byUtility;
  report.byProbability = place.byProbability;
  report.pMax = place.pMax;
  report.obstacles.basicMax = place.basicMax;
}

void fillTwoObjects(const SessionResult& r, const std::vector<std::string>& objects, QueryReport& report) {
  const SessionPairPlace& pp = *r.pair;
  const TwoObjectBest& b = pp.best;
  if (b.found) {
    report.best.found = true;
    report.best.x = b.x;
    report.best.y = b.y;
    report.best.yaw = b.yaw;
    report.best.p = b.p;
    report.best.source = b.first;  // the first object's grasp; both are in `parts`
    report.scheme = std::string(toString(b.scheme));
  }
  report.byUtility = pp.byUtility;
  report.byProbability = pp.byProbability;
  report.pMax = pp.pMax;
  report.obstacles.basicMax = pp.basicMax;
  // Each object alone, with the same obstacles and repeller: p12 can never exceed these.
  for (std::size_t k = 0; k < 2; ++k) {
    TwoObjectPart part;
    part.object = objects[k];
    part.source = k == 0 ? b.first : b.second;
    part.p = k == 0 ? b.pFirst : b.pSecond;
    part.pSingleMax = k == 0 ? pp.firstAloneMax : pp.secondAloneMax;
    report.parts.push_back(part);
  }
}

// u* of the best cell, or why there is none.
void fillUtility(const Scene& scene, bool travelKnown, const AnswerOptions& options, QueryReport& report) {
  if (travelKnown) {
    if (report.byUtility.found) {
      report.utility = report.byUtility.utility;
    } else {
      report.utilityNote = report.pMax <= 0.0
                               ? "no cell has a grasp success probability above 0"
                               : "no cell with a grasp success probability above 0 is reachable from the robot's pose";
    }
    return;
  }
  const std::string note = options.utility
                               ? "the robot's pose is outside the grid: travel time unknown, best is by probability"
                               : "travel time not computed (utility off): best is by probability";
  report.utilityNote = note;
  if (scene.task.wTime == 0.0 && scene.task.wEnergy == 0.0 && report.best.found)
    report.utility = report.best.p * scene.task.wSuccess;
}

// The intermediate grids in pipeline order, numbered like the chain of Fig. 7.20.
std::vector<Layer> queryLayers(const Session& session, const std::vector<std::string>& objects, const Grid& probability) {
  std::vector<Layer> L;
  const bool two = objects.size() == 2;
  const Scene& scene = session.scene();
  for (const std::string& name : objects) {
    const ObjectArplace& a = session.objectArplace(name);
    const std::string prefix = two ? name + "_" : std::string();
    for (const Layer& l : a.layers)
      if (l.name.rfind("type_", 0) != 0) L.push_back({prefix + l.name, l.grid});
    for (const Arm arm : scene.task.arms) L.push_back({prefix + "arm_" + std::string(toString(arm)), armMax(a, arm)});
    for (const Layer& l : a.layers)
      if (l.name.rfind("type_", 0) == 0 && !l.grid.data().empty()) L.push_back({prefix + l.name, l.grid});
    L.push_back({prefix + "merged", a.probability});
  }
  if (two) {
    const TwoObjectArplace& t = session.twoObject();
    L.push_back({"two_objects_RL", t.rl});
    L.push_back({"two_objects_LR", t.lr});
    L.push_back({"two_objects_merged", t.probability});
  }
  L.push_back({"unoccupied", unoccupied(session.occupancy())});
  if (!scene.failures.empty() && session.options().repeller) L.push_back({"repeller", session.repellerFactor()});
  L.push_back({"combined", probability});
  for (std::size_t i = 0; i < L.size(); ++i) {
    const std::string number = std::to_string(i + 1);
    L[i].name = std::string(number.size() < 2 ? "0" : "") + number + "_" + L[i].name;
  }
  return L;
}

}  // namespace

QueryAnswer answerQuery(const Scene& scene, const ModelCatalog& catalog, const std::vector<std::string>& objects,
                        const GridGeometry& world, const AnswerOptions& options) {
  checkQuery(scene, objects, options);
  Session session(queriedScene(scene, objects), catalog, sessionOptionsFor(objects, world, options, options.keepLayers));
  const SessionResult& r = session.result();
  const bool two = objects.size() == 2;
  const bool travelKnown = session.travelField() != nullptr;
  if (options.plans && !travelKnown)
    throw InvalidInput("query", "plans",
                       "plans need the travel time from the robot's pose (utility on, robot inside the grid)");

  QueryAnswer answer;
  QueryReport& report = answer.report;
  report.objects = objects;
  report.object = two ? objects[0] + "," + objects[1] : objects[0];
  report.grid = world;
  report.weights = scene.task;
  for (const std::string& name : objects) report.edgesComputed += session.objectArplace(name).edgesComputed;
  report.timingMs = queryTimings(session, r, objects);
  if (two) fillTwoObjects(r, objects, report);
  else fillOneObject(r, report);

  const Grid& probability = two ? session.pairCombined() : session.combined(objects[0]);
  const Grid& basic = two ? session.twoObject().probability : session.objectArplace(objects[0]).probability;
  report.obstacles.shapes = options.obstacles ? static_cast<int>(scene.tables.size() + scene.obstacles.size()) : 0;
  report.obstacles.robotRadius = catalog.robotRadius;
  report.repeller.radius = options.repellerOptions.radius;
  if (options.repeller) report.repeller.failures = scene.failures;
  if (const std::optional<Index2> cell = world.cellOf(Vector2(report.best.x, report.best.y)); report.best.found && cell) {
    const std::size_t i = world.linearIndex((*cell)(0), (*cell)(1));
    report.obstacles.occupiedAtBest = session.occupancy().data()[i];
    report.obstacles.basicAtBest = basic.data()[i];
    report.repeller.factorAtBest = session.repellerFactor().data()[i];
  }
  fillUtility(scene, travelKnown, options, report);
  if (options.plans) report.plans = r.plans;

  if (options.diagnose) {
    const auto start = Clock::now();
    const SessionOptions what = sessionOptionsFor(objects, world, [&] {
      AnswerOptions o = options;
      o.utility = false;
      o.plans = false;
      return o;
    }(), false);
    const BestProbabilityFunction recompute = [&](const Scene& s) {
      Session again(queriedScene(s, objects), catalog, what);
      const SessionResult& a = again.result();
      return two ? a.pair->pMax : a.objects.at(0).pMax;
    };
    report.diagnosisDetail = diagnose(scene, objects, report.pMax, recompute, options.diagnosisOptions);
    report.diagnosis = report.diagnosisDetail.verdict;
    report.timingMs["diagnosis"] = msSince(start);
  }

  if (options.keepLayers) answer.layers = queryLayers(session, objects, probability);
  answer.probability = probability;
  answer.basic = basic;
  answer.occupancy = session.occupancy();
  if (travelKnown) {
    answer.utility = two ? session.pairUtility() : session.utility(objects[0]);
    answer.travelSeconds = two ? session.pairTravelSeconds() : session.travelSeconds(objects[0]);
  }
  return answer;
}

}  // namespace arplace
