#include "arplace/pipeline/session.hpp"

#include "arplace/base/clock.hpp"
#include "arplace/base/error.hpp"
#include "arplace/utility/passability.hpp"
#include "arplace/utility/travel_search.hpp"
#include "stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace arplace {

SessionCounters& SessionCounters::operator+=(const SessionCounters& o) {
  objectArplaces += o.objectArplaces;
  occupancy += o.occupancy;
  staticMap += o.staticMap;
  repeller += o.repeller;
  combined += o.combined;
  twoObject += o.twoObject;
  pairCombined += o.pairCombined;
  blocked += o.blocked;
  travelTime += o.travelTime;
  utility += o.utility;
  planInputs += o.planInputs;
  plans += o.plans;
  return *this;
}

int SessionCounters::total() const {
  return objectArplaces + occupancy + staticMap + repeller + combined + twoObject + pairCombined + blocked +
         travelTime + utility + planInputs + plans;
}

Grid twoObjectRequiredYaw(const TwoObjectArplace& two) {
  const GridGeometry& g = two.probability.geometry();
  ARPLACE_REQUIRE(two.scheme.size() == g.cellCount() && two.yaw.size() == g.cellCount(),
                  "two-object ARPlace must have one scheme and yaw per cell");
  Grid out(g, std::numeric_limits<float>::quiet_NaN());
  std::span<float> yaw = out.data();
  for (std::size_t i = 0; i < yaw.size(); ++i)
    if (two.scheme[i] != GraspScheme::None) yaw[i] = static_cast<float>(two.yaw[i]);
  return out;
}

namespace {

using pipeline::Input;
using pipeline::Stage;
using pipeline::Version;
using pipeline::VersionClock;

constexpr std::string_view kSource = "session";

bool sameMatrix(const std::optional<Matrix2>& a, const std::optional<Matrix2>& b) {
  if (a.has_value() != b.has_value()) return false;
  return !a || *a == *b;
}

bool sameParticles(const std::vector<Particle>& a, const std::vector<Particle>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].position != b[i].position || a[i].weight != b[i].weight) return false;
  return true;
}

bool samePose(const Pose2& a, const Pose2& b) { return a.x == b.x && a.y == b.y && a.yaw == b.yaw; }

bool sameOutline(const Table& a, const Table& b) {
  if (!samePose(a.pose, b.pose) || a.outline.size() != b.outline.size() || a.height != b.height) return false;
  for (std::size_t i = 0; i < a.outline.size(); ++i)
    if (a.outline[i] != b.outline[i]) return false;
  return true;
}

bool sameMap(const std::optional<SceneMap>& a, const std::optional<SceneMap>& b) {
  if (a.has_value() != b.has_value()) return false;
  if (!a) return true;
  if (a->file != b->file || a->unknown != b->unknown || (a->cells == nullptr) != (b->cells == nullptr)) return false;
  if (a->cells == b->cells) return true;
  const OccupancyMap& x = *a->cells;
  const OccupancyMap& y = *b->cells;
  return x.width == y.width && x.height == y.height && x.resolution == y.resolution && samePose(x.origin, y.origin) &&
         x.cells == y.cells;
}

bool sameWeights(const TaskWeights& a, const TaskWeights& b) {
  return a.arms == b.arms && a.wSuccess == b.wSuccess && a.wTime == b.wTime && a.wEnergy == b.wEnergy &&
         a.manipulationSeconds == b.manipulationSeconds && a.twoObjectThreshold == b.twoObjectThreshold;
}

const Obstacle* findObstacle(const Scene& scene, const std::string& name) {
  for (const Obstacle& o : scene.obstacles)
    if (o.name == name) return &o;
  return nullptr;
}

// Every type of the belief must be known to the catalog, with a model for some arm of each grasp
// (as computeObjectArplace needs), so that a refresh never fails on an accepted update. `source`
// names the scene the object came from (its file), or the session for an update.
void checkTypesKnown(const SceneObject& o, const ModelCatalog& catalog, std::string_view source = kSource) {
  for (const auto& [type, p] : o.types) {
    if (p <= 0.0) continue;
    const std::vector<std::string>& grasps = catalog.graspsOf(type);
    if (grasps.empty())
      throw InvalidInput(source, "objects." + o.name + ".types." + type, "type unknown to the model catalog");
    for (const std::string& g : grasps)
      if (catalog.find(g, Arm::Right) == nullptr && catalog.find(g, Arm::Left) == nullptr)
        throw InvalidInput(source, "objects." + o.name + ".types." + type, "no model for grasp '" + g + "'");
  }
}

void requireFinite(const Pose2& pose, const char* field) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.yaw))
    throw InvalidInput(kSource, field, "not a finite pose");
}

// A chosen cell of a probability grid: the utility choice when the travel time is known, else the
// cell of highest p (ties to the deepest inside the plateau); nullopt when nothing has p > 0.
std::optional<std::size_t> chosenCell(const GridGeometry& world, const Grid& probability, bool travelKnown,
                                      const PlaceChoice& byUtility) {
  if (travelKnown) {
    if (!byUtility.found) return std::nullopt;
    return world.linearIndex(byUtility.ix, byUtility.iy);
  }
  const CellValue m = argmaxDeepest(probability);
  if (!m.valid() || !(m.value > 0.0f)) return std::nullopt;
  return world.linearIndex(m.ix, m.iy);
}

}  // namespace

namespace pipeline {

// ---- the values of the stages ----

struct ArplaceValue {
  ObjectArplace arplace;
  Grid requiredYaw;      // requiredYawGrid(arplace)
  CellWindow yawWritten; // the window requiredYaw was last written on (requiredYawGridInto)
  double basicMax = 0.0;  // highest p_S
};

struct CombinedValue {
  Grid grid;             // p * (1 - p_O), then * p_R when there are failures
  double max = 0.0;
  CellWindow support;    // supportWindow(grid)
};

struct RepellerValue {
  Grid grid;             // p_R, 1 everywhere without failures
  bool active = false;   // there are failures and the repeller is on
};

struct TravelValue {
  bool known = false;    // the robot is inside the world grid and the utility is on
  TravelTimeSearch* search = nullptr;  // the robot's search (Session::State::robotSearch) when known
};

struct ObjectPlaceValue {
  UtilityGrids grids;
  SessionObjectPlace place;
};

struct TwoValue {
  TwoObjectArplace two;
  Grid requiredYaw;      // twoObjectRequiredYaw(two)
  double basicMax = 0.0;
  CellWindow support;    // holds every cell > 0 of two.probability
};

struct PairPlaceValue {
  UtilityGrids grids;
  SessionPairPlace place;
};

// The stages of one object and the input its updates touch (its estimate, types and table).
struct ObjectStages {
  explicit ObjectStages(VersionClock& clock) : belief(clock) {}
  Input belief;
  Stage<ArplaceValue> arplace;
  Stage<CombinedValue> combined;
  Stage<ObjectPlaceValue> place;
  Stage<PlanObject> planObject;
};

}  // namespace pipeline

using pipeline::ArplaceValue;
using pipeline::CombinedValue;
using pipeline::ObjectPlaceValue;
using pipeline::ObjectStages;
using pipeline::PairPlaceValue;
using pipeline::RepellerValue;
using pipeline::TravelValue;
using pipeline::TwoValue;

struct Session::State {
  Scene scene;
  ModelCatalog catalog;
  SessionOptions options;
  GridGeometry world;
  VersionClock clock;

  // ---- inputs: the parts of the belief that updates replace ----
  Input robotPose{clock};
  Input robotUncertainty{clock};  // covariance or particles
  Input arms{clock};
  Input weights{clock};           // the utility's weights (w_S, w_T, w_E)
  Input planWeights{clock};       // the plans' own task fields (manipulation time, threshold)
  Input putDown{clock};
  Input failures{clock};
  Input tables{clock};            // any change of a table, its covariance included
  Input tableGeometry{clock};     // a table's pose or outline
  Input obstacles{clock};         // any change of the obstacles, their order and covariances included
  Input obstacleGeometry{clock};  // the set of obstacles, their poses and sizes
  Input pairChoice{clock};        // which two objects form the pair
  std::map<std::string, Input> tableOutline;  // per table: its pose, outline or covariance

  // ---- stages ----
  std::map<std::string, ObjectStages> objects;
  Stage<Grid> staticMap;  // the map's occupancy grown by the robot radius (mapOccupancy): constant
  Stage<Grid> occupancy;
  ObstacleGrid obstacleGrid;
  Stage<RepellerValue> repeller;
  std::vector<std::string> pair;
  Stage<TwoValue> two;
  Stage<CombinedValue> pairCombined;
  Stage<Grid> blocked;
  Stage<TravelValue> travel;
  // The robot's travel-time search: started by the travel stage, driven further by the places and
  // plans as far as their choices need (travel_search.hpp), complete with options.completeTravel.
  TravelTimeSearch robotSearch;
  std::size_t robotSettledBefore = 0;  // its settled states when the refresh in progress began
  Version robotSearchMask = 0;          // the version of `blocked` its mask is
  PlanWorld planWorld;                  // the plans' world; its mask is copied when `blocked` changes
  Version planWorldMask = 0;
  Stage<PairPlaceValue> pairPlace;
  Stage<BothPlaceGrid> both;
  Stage<std::optional<TwoObjectPlans>> plans;
  PlanFieldCache planFields;  // travel-time fields of the plans that do not start at the robot

  // ---- the refresh in progress and the results ----
  SessionCounters counting;
  std::size_t settledThisRefresh = 0;  // travel-time states settled by the refresh in progress
  std::map<std::string, double> stageMs;
  SessionResult result;
  SessionCounters last;
  SessionCounters total;

  // Recomputes `stage` with `compute(value)` when it is stale for `inputs`; counts and times it.
  // A stage's inputs are brought up to date before this is called, so the time is its own.
  template <class T, class F>
  void run(Stage<T>& stage, std::initializer_list<Version> inputs, int SessionCounters::*counter, const char* timer,
           F&& compute) {
    if (!stage.stale(inputs)) return;
    const auto start = Clock::now();
    compute(stage.value);
    stage.computed(inputs, clock);
    ++(counting.*counter);
    stageMs[timer] += msSince(start);
  }

  ObjectStages& stagesOf(const std::string& name) {
    const auto it = objects.find(name);
    if (it == objects.end()) throw InvalidInput(kSource, "objects", "no object named '" + name + "'");
    return it->second;
  }
  const SceneObject& objectNamed(const std::string& name) const { return *scene.findObject(name); }
  bool inPair(const std::string& name) const { return std::find(pair.begin(), pair.end(), name) != pair.end(); }

  void choosePair() {
    std::vector<std::string> next;
    if (options.twoObjects && !options.pair.empty()) {
      if (scene.findObject(options.pair[0]) && scene.findObject(options.pair[1])) next = options.pair;
    } else if (options.twoObjects && scene.objects.size() >= 2) {
      next = {scene.objects[0].name, scene.objects[1].name};
    }
    if (next != pair) {
      pair = std::move(next);
      pairChoice.touch(clock);
    }
  }


  // Whether the robot's search is complete (SessionOptions::completeTravel, completeTravelCells).
  bool completeTravel() const { return options.completeTravel || world.cellCount() <= options.completeTravelCells; }

  bool wantsPlace(const std::string& name) const {
    if (!options.places) return true;
    return std::find(options.places->begin(), options.places->end(), name) != options.places->end();
  }

  // ---- the stages, each with its inputs ----

  const ArplaceValue& arplace(const std::string& name) {
    ObjectStages& s = stagesOf(name);
    const SceneObject& o = objectNamed(name);
    // Particles are relative to the mean pose in the conditioning (localizationInEdgeAxes). The
    // two-object place, the plans and the layers (per arm) need the arm grids: a session that
    // reports every object may pair any of them later, one restricted to some places (a one-shot
    // query) keeps them for its pair only (and with its layers).
    const Version poseIfParticles = scene.robot.particles.empty() ? 0 : robotPose.version();
    const bool armGrids = !options.places || inPair(name) || options.keepLayers;
    run(s.arplace,
        {s.belief.version(), tableOutline.at(o.table).version(), robotUncertainty.version(), arms.version(),
         poseIfParticles, armGrids ? Version{1} : Version{0}},
        &SessionCounters::objectArplaces, "arplaces", [&](ArplaceValue& v) {
          QueryOptions q;
          q.keepArmGrids = armGrids;
          q.keepLayers = options.keepLayers;
          computeObjectArplaceInto(scene, catalog, o, world, q, v.arplace);
          requiredYawGridInto(v.arplace, v.requiredYaw, v.yawWritten);
          v.basicMax = maxIn(v.arplace.probability, v.arplace.window());
        });
    return s.arplace.value;
  }

  // The map's occupancy on the world cells: once per session (a session keeps its map).
  const Grid& staticMapGrid() {
    run(staticMap, {Version{1}}, &SessionCounters::staticMap, "obstacles",
        [&](Grid& g) { g = mapOccupancy(scene, world, catalog.robotRadius); });
    return staticMap.value;
  }

  const Grid& occupancyGrid() {
    const Grid* map = options.obstacles && scene.map ? &staticMapGrid() : nullptr;
    const Version mapVersion = map ? staticMap.version() : Version{0};
    run(occupancy, {tables.version(), obstacles.version(), mapVersion}, &SessionCounters::occupancy, "obstacles",
        [&](Grid& g) {
          if (!options.obstacles) {
            g.reset(world, 0.0f);
            return;
          }
          ObstacleOptions o = options.obstacleOptions;
          o.robotRadius = catalog.robotRadius;
          g = obstacleGrid.compute(sceneObstacleShapes(scene), world, o);
          if (map) addOccupancy(g, *map);
        });
    return occupancy.value;
  }

  const RepellerValue& repellerFactor() {
    run(repeller, {failures.version()}, &SessionCounters::repeller, "repeller", [&](RepellerValue& v) {
      v.grid.reset(world, 1.0f);
      v.active = options.repeller && !scene.failures.empty();
      if (v.active) repellerGrid(scene.failures, options.repellerOptions, v.grid);
    });
    return repeller.value;
  }

  // p * (1 - p_O), then * p_R when there are failures (the order of the one-shot query), on the
  // window `basicSupport` that holds every cell > 0 of `basic` (out's grid re-used: only its old
  // support is cleared).
  void combine(const Grid& basic, const CellWindow& basicSupport, const Grid& occ, const RepellerValue& rep,
               CombinedValue& out) const {
    refill(out.grid, basic.geometry(), 0.0f, out.support);
    const float* const b = basic.data().data();
    float* const p = out.grid.data().data();
    forEachCellIn(basic.geometry(), basicSupport, [&](std::size_t i) { p[i] = b[i]; });
    if (options.obstacles) applyObstacles(out.grid, occ, basicSupport);
    if (rep.active) multiplyInto(out.grid, rep.grid, basicSupport);
    out.max = maxIn(out.grid, basicSupport);
    out.support = supportWindow(out.grid, basicSupport);
  }

  const CombinedValue& combined(const std::string& name) {
    ObjectStages& s = stagesOf(name);
    const ArplaceValue& a = arplace(name);
    const Grid& occ = occupancyGrid();
    const RepellerValue& rep = repellerFactor();
    run(s.combined, {s.arplace.version(), occupancy.version(), repeller.version()}, &SessionCounters::combined,
        "obstacles", [&](CombinedValue& v) { combine(a.arplace.probability, a.arplace.window(), occ, rep, v); });
    return s.combined.value;
  }

  const TwoValue& twoObject() {
    const ArplaceValue& a1 = arplace(pair[0]);
    const ArplaceValue& a2 = arplace(pair[1]);
    run(two, {pairChoice.version(), stagesOf(pair[0]).arplace.version(), stagesOf(pair[1]).arplace.version()},
        &SessionCounters::twoObject, "two_objects", [&](TwoValue& v) {
          v.two = combineTwoObjects(a1.arplace, a2.arplace);
          v.requiredYaw = twoObjectRequiredYaw(v.two);
          // p12 > 0 only where both ARPlaces are.
          v.support = supportWindow(v.two.probability, a1.arplace.window().intersect(a2.arplace.window()));
          v.basicMax = maxIn(v.two.probability, v.support);
        });
    return two.value;
  }

  const CombinedValue& pairCombinedGrid() {
    const TwoValue& t = twoObject();
    const Grid& occ = occupancyGrid();
    const RepellerValue& rep = repellerFactor();
    run(pairCombined, {two.version(), occupancy.version(), repeller.version()}, &SessionCounters::pairCombined,
        "two_objects", [&](CombinedValue& v) { combine(t.two.probability, t.support, occ, rep, v); });
    return pairCombined.value;
  }

  const Grid& blockedGrid() {
    const Grid* map = scene.map ? &staticMapGrid() : nullptr;
    run(blocked, {tableGeometry.version(), obstacleGeometry.version(), staticMap.version()}, &SessionCounters::blocked,
        "travel_time", [&](Grid& g) { g = blockedCells(scene, world, catalog.robotRadius, map); });
    return blocked.value;
  }

  const TravelValue& travelTime() {
    const bool known = options.utility && world.cellOf(scene.robot.pose.translation()).has_value();
    if (!known) {
      // Nothing to compute (and nothing counted): the dependants see a new version only when the
      // travel time becomes unknown.
      if (travel.stale({Version{0}})) {
        travel.value.known = false;
        travel.computed({Version{0}}, clock);
      }
      return travel.value;
    }
    const Grid& mask = blockedGrid();
    run(travel, {blocked.version(), robotPose.version()}, &SessionCounters::travelTime, "travel_time",
        [&](TravelValue& v) {
          // The mask is copied into the search only when it changed.
          if (robotSearch.started() && robotSearchMask == blocked.version())
            robotSearch.restart(scene.robot.pose, options.motion);
          else
            robotSearch.start(mask, scene.robot.pose, options.motion);
          robotSearchMask = blocked.version();
          robotSettledBefore = 0;
          if (completeTravel()) robotSearch.complete();
          v.known = true;
          v.search = &robotSearch;
        });
    return travel.value;
  }

  // The utility grids and both choices of a final grid when the travel time is known (else no
  // grids and no choices), and the cell the place is: chosenCell.
  // With a bounded search the choices are made by the search (the complete field's, bit for bit) and
  // the grids hold the cells of the probability's support reached by the limit the choices needed
  // (the same limit however far other questions drove the search).
  std::optional<std::size_t> evaluatePlace(const TravelValue& t, const CombinedValue& combined, const Grid& requiredYaw,
                                           UtilityGrids& grids, PlaceChoice& byUtility, PlaceChoice& byProbability) {
    const Grid& probability = combined.grid;
    if (t.known && completeTravel()) {
      evaluateUtilityInto(t.search->field(), probability, requiredYaw, scene.task, options.energy, grids);
      byUtility = grids.byUtility;
      byProbability = grids.byProbability;
    } else if (t.known) {
      TravelTimeSearch& search = *t.search;
      double limit = 0.0;
      ChoiceOptions o;
      o.decidedAt = &limit;
      o.support = &combined.support;
      byUtility = search.bestByUtility(probability, requiredYaw, scene.task, options.energy, o);
      byProbability = search.bestByProbability(probability, requiredYaw, scene.task, options.energy, &combined.support);
      if (byProbability.found && byProbability.seconds < kInf) limit = std::max(limit, byProbability.seconds);
      search.searchUpTo(limit);
      utilityGridsWithin(search.field(), probability, requiredYaw, scene.task, options.energy, limit, combined.support,
                         grids);
      grids.byUtility = byUtility;
      grids.byProbability = byProbability;
    } else {
      grids = {};
    }
    return chosenCell(world, probability, t.known, byUtility);
  }

  const ObjectPlaceValue& objectPlace(const std::string& name) {
    ObjectStages& s = stagesOf(name);
    const ArplaceValue& a = arplace(name);
    const CombinedValue& c = combined(name);
    const TravelValue& t = travelTime();
    run(s.place, {s.combined.version(), s.arplace.version(), travel.version(), weights.version()},
        &SessionCounters::utility, "utility", [&](ObjectPlaceValue& v) {
          SessionObjectPlace& place = v.place;
          place = {};
          place.object = name;
          if (const std::optional<std::size_t> cell =
                  evaluatePlace(t, c, a.requiredYaw, v.grids, place.byUtility, place.byProbability)) {
            place.best = placeAt(c.grid, a.arplace, *cell);
            place.source = place.best.source;
          }
          place.pMax = c.max;
          place.basicMax = a.basicMax;
        });
    return s.place.value;
  }

  const PairPlaceValue& pairPlaceOf() {
    const TwoValue& t = twoObject();
    const CombinedValue& c = pairCombinedGrid();
    const TravelValue& tt = travelTime();
    const ArplaceValue& a1 = arplace(pair[0]);
    const ArplaceValue& a2 = arplace(pair[1]);
    const CombinedValue& alone1 = combined(pair[0]);
    const CombinedValue& alone2 = combined(pair[1]);
    run(pairPlace,
        {pairCombined.version(), two.version(), travel.version(), weights.version(),
         stagesOf(pair[0]).combined.version(), stagesOf(pair[1]).combined.version()},
        &SessionCounters::utility, "utility", [&](PairPlaceValue& v) {
          SessionPairPlace& pp = v.place;
          pp = {};
          pp.first = pair[0];
          pp.second = pair[1];
          if (const std::optional<std::size_t> cell =
                  evaluatePlace(tt, c, t.requiredYaw, v.grids, pp.byUtility, pp.byProbability)) {
            pp.best = twoObjectPlaceAt(c.grid, t.two, a1.arplace, a2.arplace, *cell);
            pp.scheme = pp.best.scheme;
            pp.firstSource = pp.best.first;
            pp.secondSource = pp.best.second;
            pp.pFirst = pp.best.pFirst;
            pp.pSecond = pp.best.pSecond;
          }
          pp.pMax = c.max;
          pp.basicMax = t.basicMax;
          pp.firstAloneMax = alone1.max;
          pp.secondAloneMax = alone2.max;
        });
    return pairPlace.value;
  }

  const PlanObject& planObject(const std::string& name) {
    ObjectStages& s = stagesOf(name);
    const ArplaceValue& a = arplace(name);
    const Grid& occ = occupancyGrid();
    const RepellerValue& rep = repellerFactor();
    run(s.planObject, {s.arplace.version(), occupancy.version(), repeller.version()}, &SessionCounters::planInputs,
        "plans", [&](PlanObject& v) {
          makePlanObjectInto(name, a.arplace, options.obstacles ? &occ : nullptr, rep.active ? &rep.grid : nullptr, v);
        });
    return s.planObject.value;
  }

  const BothPlaceGrid& bothPlace() {
    const TwoValue& t = twoObject();
    const ArplaceValue& a1 = arplace(pair[0]);
    const ArplaceValue& a2 = arplace(pair[1]);
    const Grid& occ = occupancyGrid();
    const RepellerValue& rep = repellerFactor();
    run(both, {two.version(), occupancy.version(), repeller.version()}, &SessionCounters::planInputs, "plans",
        [&](BothPlaceGrid& v) {
          makeBothPlaceGridInto(t.two, a1.arplace, a2.arplace, options.obstacles ? &occ : nullptr,
                                rep.active ? &rep.grid : nullptr, v);
        });
    return both.value;
  }

  const std::optional<TwoObjectPlans>& planChoice() {
    const TravelValue& t = travelTime();
    if (!t.known || !scene.putDown) {
      if (plans.stale({Version{0}})) {
        plans.value.reset();
        plans.computed({Version{0}}, clock);
      }
      return plans.value;
    }
    const PlanObject& first = planObject(pair[0]);
    const PlanObject& second = planObject(pair[1]);
    const BothPlaceGrid& b = bothPlace();
    const Grid& mask = blockedGrid();
    run(plans,
        {stagesOf(pair[0]).planObject.version(), stagesOf(pair[1]).planObject.version(), both.version(),
         blocked.version(), travel.version(), weights.version(), planWeights.version(), putDown.version()},
        &SessionCounters::plans, "plans", [&](std::optional<TwoObjectPlans>& v) {
          PlanWorld& w = planWorld;
          if (planWorldMask != blocked.version()) {
            w.blocked = mask;
            planWorldMask = blocked.version();
          }
          w.robot = scene.robot.pose;
          w.putDown = *scene.putDown;
          w.task = scene.task;
          w.motion = options.motion;
          w.energy = options.energy;
          v = evaluatePlans(w, first, second, b, t.search, &planFields);
          if (v) settledThisRefresh += v->statesSettled;
        });
    return plans.value;
  }

  // ---- the refresh: pull the outputs, then report ----
  void refresh() {
    const auto start = Clock::now();
    counting = {};
    settledThisRefresh = 0;
    robotSettledBefore = robotSearch.started() ? robotSearch.settledStates() : 0;
    stageMs = {{"arplaces", 0.0},    {"obstacles", 0.0}, {"repeller", 0.0}, {"two_objects", 0.0},
               {"travel_time", 0.0}, {"utility", 0.0},   {"plans", 0.0}};
    // The grids every result shows, also when no place needs them.
    occupancyGrid();
    repellerFactor();
    if (options.utility) blockedGrid();
    result.objects.clear();
    for (const SceneObject& o : scene.objects)
      if (wantsPlace(o.name)) result.objects.push_back(objectPlace(o.name).place);
    result.pair.reset();
    result.plans.reset();
    if (!pair.empty()) {
      result.pair = pairPlaceOf().place;
      if (options.plans) result.plans = planChoice();
    }
    result.recomputed = counting;
    result.refreshMs = msSince(start);
    result.stageMs = stageMs;
    if (robotSearch.started()) settledThisRefresh += robotSearch.settledStates() - robotSettledBefore;
    result.statesSettled = settledThisRefresh;
    last = counting;
    total += counting;
  }

  void invalidateEverything() {
    for (auto& [name, s] : objects) {
      s.arplace.invalidate();
      s.combined.invalidate();
      s.place.invalidate();
      s.planObject.invalidate();
    }
    occupancy.invalidate();  // (not staticMap: it depends only on the map, which the session keeps)
    repeller.invalidate();
    two.invalidate();
    pairCombined.invalidate();
    blocked.invalidate();
    travel.invalidate();
    pairPlace.invalidate();
    both.invalidate();
    plans.invalidate();
    planFields.clear();
  }

  // ---- recording updates ----
  void addObjectStages(const SceneObject& o) { objects.insert_or_assign(o.name, ObjectStages(clock)); }
  void touchTableInputs(const std::string& name, bool geometryChanged) {
    tables.touch(clock);
    tableOutline.at(name).touch(clock);  // its objects: the edge's pose and its uncertainty
    if (geometryChanged) tableGeometry.touch(clock);
  }
  void touchObstacles(bool geometryChanged) {
    obstacles.touch(clock);
    if (geometryChanged) obstacleGeometry.touch(clock);
  }
  // The obstacles of `next` (the same set as now) in its order. The occupancies are summed in
  // scene order, so a new order is a new grid (round-off).
  void takeOrderOf(const std::vector<Obstacle>& next) {
    const bool reordered = !std::equal(scene.obstacles.begin(), scene.obstacles.end(), next.begin(), next.end(),
                                       [](const Obstacle& a, const Obstacle& b) { return a.name == b.name; });
    if (reordered) touchObstacles(false);
    scene.obstacles = next;
  }
};

Session::Session(Scene scene, ModelCatalog catalog, SessionOptions options) : s_(std::make_unique<State>()) {
  validateScene(scene, scene.source);
  validateMotionModel(options.motion, kSource);
  validateEnergyModel(options.energy, kSource);
  if (!options.pair.empty()) {
    if (options.pair.size() != 2 || options.pair[0] == options.pair[1])
      throw InvalidInput(kSource, "options.pair", "two different object names expected");
    for (const std::string& name : options.pair)
      if (scene.findObject(name) == nullptr)
        throw InvalidInput(kSource, "options.pair", "no object named '" + name + "'");
  }
  if (options.places)
    for (const std::string& name : *options.places)
      if (scene.findObject(name) == nullptr)
        throw InvalidInput(kSource, "options.places", "no object named '" + name + "'");
  for (const SceneObject& o : scene.objects) checkTypesKnown(o, catalog, scene.source);
  s_->world = options.world ? *options.world : sceneGridGeometry(scene);
  s_->scene = std::move(scene);
  s_->catalog = std::move(catalog);
  s_->options = std::move(options);
  for (const Table& t : s_->scene.tables) s_->tableOutline.emplace(t.name, Input(s_->clock));
  for (const SceneObject& o : s_->scene.objects) s_->addObjectStages(o);
  s_->choosePair();
}

Session::~Session() = default;
Session::Session(Session&&) noexcept = default;
Session& Session::operator=(Session&&) noexcept = default;

void Session::moveRobot(const Pose2& pose) {
  requireFinite(pose, "robot.pose");
  const Pose2 p{pose.x, pose.y, normalizeAngle(pose.yaw)};
  if (samePose(p, s_->scene.robot.pose)) return;
  s_->scene.robot.pose = p;
  s_->robotPose.touch(s_->clock);
}

void Session::setRobotEstimate(const RobotEstimate& robot) {
  Scene next = s_->scene;
  next.robot = robot;
  next.robot.pose.yaw = normalizeAngle(robot.pose.yaw);
  validateScene(next, kSource);
  const RobotEstimate& old = s_->scene.robot;
  const bool uncertaintyChanged =
      old.covariance != next.robot.covariance || !sameParticles(old.particles, next.robot.particles);
  const bool poseChanged = !samePose(old.pose, next.robot.pose);
  s_->scene.robot = next.robot;
  if (uncertaintyChanged) s_->robotUncertainty.touch(s_->clock);
  if (poseChanged) s_->robotPose.touch(s_->clock);
}

void Session::setObjectEstimate(const std::string& name, const Vector2& position, std::optional<double> yaw,
                                const Matrix3& covariance) {
  ObjectStages& stages = s_->stagesOf(name);
  Scene next = s_->scene;
  SceneObject* o = nullptr;
  for (SceneObject& x : next.objects)
    if (x.name == name) o = &x;
  o->position = position;
  o->yaw = yaw ? std::optional<double>(normalizeAngle(*yaw)) : std::nullopt;
  o->covariance = covariance;
  validateScene(next, kSource);
  s_->scene = std::move(next);
  stages.belief.touch(s_->clock);
}

void Session::setObjectTypes(const std::string& name, std::vector<std::pair<std::string, double>> types) {
  ObjectStages& stages = s_->stagesOf(name);
  Scene next = s_->scene;
  for (SceneObject& x : next.objects)
    if (x.name == name) {
      x.types = std::move(types);
      checkTypesKnown(x, s_->catalog);
    }
  validateScene(next, kSource);
  s_->scene = std::move(next);
  stages.belief.touch(s_->clock);
}

void Session::addObject(const SceneObject& object) {
  Scene next = s_->scene;
  next.objects.push_back(object);
  validateScene(next, kSource);
  checkTypesKnown(object, s_->catalog);
  s_->scene = std::move(next);
  s_->addObjectStages(object);
  s_->choosePair();
}

void Session::removeObject(const std::string& name) {
  s_->stagesOf(name);
  auto& objs = s_->scene.objects;
  objs.erase(std::remove_if(objs.begin(), objs.end(), [&](const SceneObject& o) { return o.name == name; }),
             objs.end());
  s_->objects.erase(name);
  s_->choosePair();
}

void Session::addObstacle(const Obstacle& obstacle) {
  if (findObstacle(s_->scene, obstacle.name) != nullptr)
    throw InvalidInput(kSource, "obstacles", "an obstacle named '" + obstacle.name + "' exists already");
  Scene next = s_->scene;
  next.obstacles.push_back(obstacle);
  validateScene(next, kSource);
  s_->scene = std::move(next);
  s_->touchObstacles(true);
}

void Session::removeObstacle(const std::string& name) {
  auto& obs = s_->scene.obstacles;
  const auto it = std::find_if(obs.begin(), obs.end(), [&](const Obstacle& o) { return o.name == name; });
  if (it == obs.end()) throw InvalidInput(kSource, "obstacles", "no obstacle named '" + name + "'");
  obs.erase(it);
  s_->touchObstacles(true);
}

void Session::moveObstacle(const std::string& name, const Pose2& pose, std::optional<Matrix2> covariance) {
  Scene next = s_->scene;
  Obstacle* found = nullptr;
  for (Obstacle& o : next.obstacles)
    if (o.name == name) found = &o;
  if (found == nullptr) throw InvalidInput(kSource, "obstacles", "no obstacle named '" + name + "'");
  const bool poseChanged = !samePose(found->pose, pose);
  found->pose = {pose.x, pose.y, normalizeAngle(pose.yaw)};
  if (covariance) found->covariance = covariance;
  validateScene(next, kSource);
  s_->scene = std::move(next);
  s_->touchObstacles(poseChanged);
}

void Session::setTable(const Table& table) {
  Scene next = s_->scene;
  Table* found = nullptr;
  for (Table& t : next.tables)
    if (t.name == table.name) found = &t;
  if (found == nullptr) throw InvalidInput(kSource, "tables", "no table named '" + table.name + "'");
  const bool geometryChanged = !sameOutline(*found, table);
  const bool covarianceChanged = !sameMatrix(found->covariance, table.covariance);
  *found = table;
  validateScene(next, kSource);
  s_->scene = std::move(next);
  if (geometryChanged || covarianceChanged) s_->touchTableInputs(table.name, geometryChanged);
}

void Session::recordFailure(const Vector2& place) {
  if (!std::isfinite(place.x()) || !std::isfinite(place.y()))
    throw InvalidInput(kSource, "failures", "not a finite position");
  s_->scene.failures.push_back(place);
  s_->failures.touch(s_->clock);
}

void Session::clearFailures() {
  if (s_->scene.failures.empty()) return;
  s_->scene.failures.clear();
  s_->failures.touch(s_->clock);
}

void Session::setWeights(const TaskWeights& weights) {
  Scene next = s_->scene;
  next.task = weights;
  validateScene(next, kSource);
  const TaskWeights& old = s_->scene.task;
  const bool armsChanged = next.task.arms != old.arms;
  const bool utilityChanged =
      next.task.wSuccess != old.wSuccess || next.task.wTime != old.wTime || next.task.wEnergy != old.wEnergy;
  const bool plansChanged = next.task.manipulationSeconds != old.manipulationSeconds ||
                            next.task.twoObjectThreshold != old.twoObjectThreshold;
  s_->scene = std::move(next);
  if (armsChanged) s_->arms.touch(s_->clock);
  if (utilityChanged) s_->weights.touch(s_->clock);
  if (plansChanged) s_->planWeights.touch(s_->clock);
}

void Session::setPutDown(std::optional<Pose2> pose) {
  if (pose) requireFinite(*pose, "put_down");
  s_->scene.putDown = pose ? std::optional<Pose2>(Pose2{pose->x, pose->y, normalizeAngle(pose->yaw)}) : std::nullopt;
  s_->putDown.touch(s_->clock);
}

namespace {

// The parts of the belief a session keeps: applyScene rejects a next belief that changes them.
void checkKeptParts(const Scene& cur, const Scene& next, const ModelCatalog& catalog) {
  if (next.version != cur.version || next.grid.resolution != cur.grid.resolution ||
      next.grid.bounds != cur.grid.bounds)
    throw InvalidInput(kSource, "grid", "a session keeps its grid; start a new session for another one");
  if (next.samples.objectSamples != cur.samples.objectSamples || next.samples.seed != cur.samples.seed)
    throw InvalidInput(kSource, "samples", "a session keeps its sample count and seed");
  if (next.models != cur.models) throw InvalidInput(kSource, "models", "a session keeps its models");
  if (!sameMap(cur.map, next.map)) throw InvalidInput(kSource, "map", "a session keeps its map");
  if (next.tables.size() != cur.tables.size())
    throw InvalidInput(kSource, "tables", "a session keeps its set of tables (update them with setTable)");
  for (const Table& t : next.tables)
    if (cur.findTable(t.name) == nullptr)
      throw InvalidInput(kSource, "tables", "unknown table '" + t.name + "' (a session keeps its set of tables)");
  for (const SceneObject& o : next.objects) checkTypesKnown(o, catalog, next.source);
}

void applyRobot(Session& session, const RobotEstimate& next) {
  const RobotEstimate& r = session.scene().robot;
  if (r.covariance != next.covariance || !sameParticles(r.particles, next.particles))
    session.setRobotEstimate(next);
  else if (!samePose(r.pose, next.pose))
    session.moveRobot(next.pose);
}

void applyTables(Session& session, const std::vector<Table>& next) {
  for (const Table& t : next) {
    const Table& old = *session.scene().findTable(t.name);
    if (!sameOutline(old, t) || !sameMatrix(old.covariance, t.covariance)) session.setTable(t);
  }
}

// Obstacles by name: removed, added, resized (removed and added) or moved.
void applyObstacles(Session& session, const std::vector<Obstacle>& next) {
  std::vector<std::string> gone;
  for (const Obstacle& o : session.scene().obstacles)
    if (std::none_of(next.begin(), next.end(), [&](const Obstacle& n) { return n.name == o.name; }))
      gone.push_back(o.name);
  for (const std::string& name : gone) session.removeObstacle(name);
  for (const Obstacle& o : next) {
    const Obstacle* old = findObstacle(session.scene(), o.name);
    if (old == nullptr) {
      session.addObstacle(o);
    } else if (old->length != o.length || old->width != o.width ||
               old->covariance.has_value() != o.covariance.has_value()) {
      session.removeObstacle(o.name);
      session.addObstacle(o);
    } else if (!samePose(old->pose, o.pose) || !sameMatrix(old->covariance, o.covariance)) {
      session.moveObstacle(o.name, o.pose, o.covariance);
    }
  }
}

// Objects by name: removed, added, moved to another table (removed and added), new estimate or
// type belief.
void applyObjects(Session& session, const Scene& next) {
  std::vector<std::string> gone;
  for (const SceneObject& o : session.scene().objects)
    if (next.findObject(o.name) == nullptr) gone.push_back(o.name);
  for (const std::string& name : gone) session.removeObject(name);
  for (const SceneObject& o : next.objects) {
    const SceneObject* old = session.scene().findObject(o.name);
    if (old == nullptr) {
      session.addObject(o);
    } else if (old->table != o.table) {
      session.removeObject(o.name);
      session.addObject(o);
    } else {
      if (old->position != o.position || old->yaw != o.yaw || old->covariance != o.covariance)
        session.setObjectEstimate(o.name, o.position, o.yaw, o.covariance);
      if (session.scene().findObject(o.name)->types != o.types) session.setObjectTypes(o.name, o.types);
    }
  }
}

// New failures are appended; any other change starts the list anew.
void applyFailures(Session& session, const std::vector<Vector2>& next) {
  const std::vector<Vector2>& f = session.scene().failures;
  const bool appended = next.size() >= f.size() && std::equal(f.begin(), f.end(), next.begin());
  if (!appended) session.clearFailures();
  for (std::size_t i = session.scene().failures.size(); i < next.size(); ++i) session.recordFailure(next[i]);
}

void applyTask(Session& session, const Scene& next) {
  if (!sameWeights(session.scene().task, next.task)) session.setWeights(next.task);
  const std::optional<Pose2>& pd = session.scene().putDown;
  if (pd.has_value() != next.putDown.has_value() || (pd && !samePose(*pd, *next.putDown)))
    session.setPutDown(next.putDown);
}

}  // namespace

void Session::applyScene(const Scene& next) {
  validateScene(next, next.source);
  checkKeptParts(s_->scene, next, s_->catalog);
  applyRobot(*this, next.robot);
  applyTables(*this, next.tables);
  applyObstacles(*this, next.obstacles);
  s_->takeOrderOf(next.obstacles);
  applyObjects(*this, next);
  s_->scene.objects = next.objects;
  s_->choosePair();
  applyFailures(*this, next.failures);
  applyTask(*this, next);
}

void Session::invalidateAll() { s_->invalidateEverything(); }

const SessionResult& Session::result() {
  s_->refresh();
  return s_->result;
}

const SessionCounters& Session::lastRecomputed() const { return s_->last; }
const SessionCounters& Session::totalRecomputed() const { return s_->total; }
const Scene& Session::scene() const { return s_->scene; }
const ModelCatalog& Session::catalog() const { return s_->catalog; }
const SessionOptions& Session::options() const { return s_->options; }
const GridGeometry& Session::world() const { return s_->world; }

namespace {
const ObjectStages& stagesNamed(const std::map<std::string, ObjectStages>& objects, const std::string& name) {
  const auto it = objects.find(name);
  if (it == objects.end()) throw InvalidInput(kSource, "objects", "no object named '" + name + "'");
  return it->second;
}
}  // namespace

const ObjectArplace& Session::objectArplace(const std::string& name) const {
  return stagesNamed(s_->objects, name).arplace.value.arplace;
}
const Grid& Session::combined(const std::string& name) const { return stagesNamed(s_->objects, name).combined.value.grid; }
const Grid& Session::utility(const std::string& name) const {
  return stagesNamed(s_->objects, name).place.value.grids.utility;
}
const Grid& Session::travelSeconds(const std::string& name) const {
  return stagesNamed(s_->objects, name).place.value.grids.costs.seconds;
}
const std::vector<std::string>& Session::pairObjects() const { return s_->pair; }
const TwoObjectArplace& Session::twoObject() const {
  ARPLACE_REQUIRE(!s_->pair.empty(), "the session has no pair of objects");
  return s_->two.value.two;
}
const Grid& Session::pairCombined() const {
  ARPLACE_REQUIRE(!s_->pair.empty(), "the session has no pair of objects");
  return s_->pairCombined.value.grid;
}
const Grid& Session::pairUtility() const {
  ARPLACE_REQUIRE(!s_->pair.empty(), "the session has no pair of objects");
  return s_->pairPlace.value.grids.utility;
}
const Grid& Session::pairTravelSeconds() const {
  ARPLACE_REQUIRE(!s_->pair.empty(), "the session has no pair of objects");
  return s_->pairPlace.value.grids.costs.seconds;
}
const Grid& Session::pairRequiredYaw() const {
  ARPLACE_REQUIRE(!s_->pair.empty(), "the session has no pair of objects");
  return s_->two.value.requiredYaw;
}
const Grid& Session::occupancy() const { return s_->occupancy.value; }
const Grid& Session::repellerFactor() const { return s_->repeller.value.grid; }
const Grid& Session::blocked() const { return s_->blocked.value; }
const TravelTimeField* Session::travelField() const {
  return s_->travel.value.known ? &s_->robotSearch.field() : nullptr;
}

}  // namespace arplace
