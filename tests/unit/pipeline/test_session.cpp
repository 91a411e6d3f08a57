// Tests of the incremental session (pipeline/session.hpp): after every kind of update the session's
// grids equal, bit for bit, a recomputation from scratch with the public pipeline functions (and a
// fresh session) on the updated scene with the same seed, and its counters show that only the
// stages the update touched were recomputed.
#include "arplace/pipeline/session.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/scene_yaml.hpp"
#include "arplace/pipeline/report.hpp"
#include "arplace/utility/passability.hpp"
#include "arplace/utility/plans.hpp"
#include "support/errors.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <set>

namespace arplace {
namespace {

// The case study's kitchen, small: the kitchen table (edges 0 east, 1 north, 2 west, 3 south), a
// worktable below it, obj1 and obj2 of 7.2 and 7.5 (two types each, unknown yaw), the dishwasher.
Scene caseStudy() {
  Scene s;
  s.grid.resolution = 0.05;
  s.grid.bounds = std::array<double, 4>{1.4, 0.2, 5.4, 4.2};
  s.samples = {24, 3};
  s.robot.pose = Pose2{4.2, 3.2, -3.0 * kPi / 4.0};
  s.robot.covariance = Vector3(0.0016, 0.0016, 0.0).asDiagonal();
  Table table = Table::rectangle("kitchen_table", Pose2{3.1, 1.7, kPi / 2}, 1.2, 0.8);
  table.covariance = Matrix2::Identity() * 0.0036;
  s.tables.push_back(table);
  s.obstacles.push_back(Obstacle{"worktable", Pose2{3.6, 0.45, 0.0}, 1.6, 0.5, Matrix2::Identity() * 0.0004});
  SceneObject o1;
  o1.name = "obj1";
  o1.table = "kitchen_table";
  o1.position = Vector2(2.93, 1.50);
  o1.covariance = Vector3(0.0144, 0.0144, 0.0).asDiagonal();
  o1.types = {{"cup", 0.45}, {"glass", 0.55}};
  s.objects.push_back(o1);
  SceneObject o2 = o1;
  o2.name = "obj2";
  o2.position = Vector2(3.0, 1.9);
  o2.covariance = Vector3(0.0064, 0.0064, 0.0).asDiagonal();
  o2.types = {{"cup", 0.25}, {"glass", 0.75}};
  s.objects.push_back(o2);
  s.task.wTime = 0.1;
  s.putDown = Pose2{4.8, 3.6, 0.0};
  return s;
}

bool sameBits(const Grid& a, const Grid& b) {
  if (!(a.geometry() == b.geometry())) return false;
  if (a.data().size() != b.data().size()) return false;
  return std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)) == 0;
}

#define EXPECT_SAME_GRID(a, b) EXPECT_TRUE(sameBits((a), (b))) << #a " differs from " #b

// The utility grids of a session against those of a complete field: bit-identical with
// SessionOptions::completeTravel; else each cell is the complete one's or not reached (+inf time,
// -inf utility), the cells not reached are those of the support beyond one time limit (every
// reached time is below every unreached one), and none of them could have been chosen (its
// utility is below the best).
void expectUtilityGrids(const Session& session, const Grid& seconds, const Grid& utility, const PlaceUtility& u,
                        const Grid& probability) {
  const SessionOptions& o = session.options();
  if (o.completeTravel || session.world().cellCount() <= o.completeTravelCells) {
    EXPECT_SAME_GRID(seconds, u.costs.seconds);
    EXPECT_SAME_GRID(utility, u.utility);
    return;
  }
  ASSERT_EQ(seconds.geometry(), u.costs.seconds.geometry());
  const float inf = std::numeric_limits<float>::infinity();
  float latestReached = 0.0f, earliestUnreached = inf;
  for (std::size_t i = 0; i < seconds.data().size(); ++i) {
    const float t = seconds.data()[i], full = u.costs.seconds.data()[i];
    const float v = utility.data()[i], fullU = u.utility.data()[i];
    if (t == inf) {
      if (full < inf && probability.data()[i] > 0.0f) earliestUnreached = std::min(earliestUnreached, full);
      EXPECT_EQ(v, -inf);
      if (u.byUtility.found) {
        EXPECT_LT(fullU, u.byUtility.utility);
      }
    } else {
      ASSERT_EQ(t, full) << i;
      ASSERT_EQ(v, fullU) << i;
      if (probability.data()[i] > 0.0f) latestReached = std::max(latestReached, t);
    }
  }
  EXPECT_LE(latestReached, earliestUnreached);
}

void expectSameChoice(const PlaceChoice& a, const PlaceChoice& b) {
  EXPECT_EQ(a.found, b.found);
  EXPECT_EQ(a.ix, b.ix);
  EXPECT_EQ(a.iy, b.iy);
  if (a.found) {
    EXPECT_EQ(a.utility, b.utility);
    EXPECT_EQ(a.p, b.p);
    EXPECT_EQ(a.seconds, b.seconds);
  }
}

// From scratch with the pipeline functions: per object computeObjectArplace, p_O, repeller,
// evaluatePlaceUtility (its own mask and Dijkstra); the pair through combineTwoObjects; the plans
// through makePlanWorld / evaluatePlans without reuse.
void expectEqualsFullRecomputation(Session& session) {
  const SessionResult& r = session.result();
  const Scene& scene = session.scene();
  const ModelCatalog& catalog = session.catalog();
  const GridGeometry& world = session.world();
  QueryOptions q;
  q.keepArmGrids = true;
  ObstacleOptions oo;
  oo.robotRadius = catalog.robotRadius;
  const Grid occupancy = obstacleProbability(scene, world, oo);
  EXPECT_SAME_GRID(session.occupancy(), occupancy);
  Grid repeller(world, 1.0f);
  if (!scene.failures.empty()) repellerGrid(scene.failures, RepellerOptions{}, repeller);
  EXPECT_SAME_GRID(session.repellerFactor(), repeller);
  EXPECT_SAME_GRID(session.blocked(), blockedCells(scene, world, catalog.robotRadius));

  ASSERT_EQ(r.objects.size(), scene.objects.size());
  std::map<std::string, ObjectArplace> arplaces;
  for (std::size_t k = 0; k < scene.objects.size(); ++k) {
    const SceneObject& o = scene.objects[k];
    SCOPED_TRACE(o.name);
    ObjectArplace a = computeObjectArplace(scene, catalog, o, world, q);
    EXPECT_SAME_GRID(session.objectArplace(o.name).probability, a.probability);
    EXPECT_EQ(session.objectArplace(o.name).label, a.label);
    Grid combined = a.probability;
    applyObstacles(combined, occupancy);
    if (!scene.failures.empty()) multiplyInto(combined, repeller);
    EXPECT_SAME_GRID(session.combined(o.name), combined);
    // The query pipeline gives the same combined grid.
    AnswerOptions ao;
    ao.diagnose = false;
    EXPECT_SAME_GRID(session.combined(o.name), answerQuery(scene, catalog, {o.name}, world, ao).probability);
    const PlaceUtility u = evaluatePlaceUtility(scene, catalog.robotRadius, combined, requiredYawGrid(a));
    expectUtilityGrids(session, session.travelSeconds(o.name), session.utility(o.name), u, combined);
    EXPECT_EQ(r.objects[k].object, o.name);
    expectSameChoice(r.objects[k].byUtility, u.byUtility);
    expectSameChoice(r.objects[k].byProbability, u.byProbability);
    arplaces.emplace(o.name, std::move(a));
  }
  const std::vector<std::string>& pair = session.pairObjects();
  ASSERT_EQ(r.pair.has_value(), !pair.empty());
  if (pair.empty()) return;
  const ObjectArplace& a1 = arplaces.at(pair[0]);
  const ObjectArplace& a2 = arplaces.at(pair[1]);
  const TwoObjectArplace two = combineTwoObjects(a1, a2);
  EXPECT_SAME_GRID(session.twoObject().probability, two.probability);
  Grid p12 = two.probability;
  applyObstacles(p12, occupancy);
  if (!scene.failures.empty()) multiplyInto(p12, repeller);
  EXPECT_SAME_GRID(session.pairCombined(), p12);
  AnswerOptions ao;
  ao.diagnose = false;
  EXPECT_SAME_GRID(session.pairCombined(), answerQuery(scene, catalog, pair, world, ao).probability);
  const PlaceUtility u = evaluatePlaceUtility(scene, catalog.robotRadius, p12, twoObjectRequiredYaw(two));
  expectUtilityGrids(session, session.pairTravelSeconds(), session.pairUtility(), u, p12);
  expectSameChoice(r.pair->byUtility, u.byUtility);

  ASSERT_EQ(r.plans.has_value(), scene.putDown.has_value());
  if (!scene.putDown) return;
  const Grid* rep = scene.failures.empty() ? nullptr : &repeller;
  const PlanObject po1 = makePlanObject(pair[0], a1, &occupancy, rep);
  const PlanObject po2 = makePlanObject(pair[1], a2, &occupancy, rep);
  const BothPlaceGrid both = makeBothPlaceGrid(two, a1, a2, &occupancy, rep);
  const PlanWorld pw = makePlanWorld(scene, world, catalog.robotRadius);
  const TwoObjectPlans plans = evaluatePlans(pw, po1, po2, both);
  EXPECT_EQ(r.plans->best, plans.best);
  EXPECT_EQ(r.plans->byThreshold, plans.byThreshold);
  for (int k = 0; k < kPlanCount; ++k) {
    SCOPED_TRACE(k);
    EXPECT_EQ(r.plans->plans[k].feasible, plans.plans[k].feasible);
    EXPECT_EQ(r.plans->plans[k].utility, plans.plans[k].utility);
    EXPECT_EQ(r.plans->plans[k].seconds, plans.plans[k].seconds);
    EXPECT_EQ(r.plans->plans[k].p, plans.plans[k].p);
  }

  // And a fresh session on the same belief gives the same results.
  Session fresh(scene, catalog, session.options());
  const SessionResult& f = fresh.result();
  for (const SceneObject& o : scene.objects) {
    EXPECT_SAME_GRID(fresh.utility(o.name), session.utility(o.name));
    EXPECT_SAME_GRID(fresh.combined(o.name), session.combined(o.name));
  }
  EXPECT_SAME_GRID(fresh.pairUtility(), session.pairUtility());
  EXPECT_EQ(f.plans->best, r.plans->best);
}

SessionOptions optionsFor(const Scene&) { return SessionOptions{}; }

// A building's map under the case-study kitchen: a wall with a door between the robot and the
// table, and unknown space beyond x = 5.2 m.
Scene caseStudyOnAMap() {
  Scene s = caseStudy();
  auto map = std::make_shared<OccupancyMap>();
  map->width = 90;  // 4.5 m x 4.5 m at 5 cm from (1.2, 0.0)
  map->height = 90;
  map->resolution = 0.05;
  map->origin = Pose2{1.2, 0.0, 0.0};
  map->cells.assign(90 * 90, 0);
  for (int iy = 0; iy < 90; ++iy) {
    for (int ix = 0; ix < 90; ++ix) {
      const double x = 1.2 + (ix + 0.5) * 0.05, y = (iy + 0.5) * 0.05;
      std::int8_t& v = map->cells[static_cast<std::size_t>(iy) * 90 + static_cast<std::size_t>(ix)];
      if (y > 2.6 && y < 2.7 && !(x > 3.6 && x < 4.6)) v = 100;  // the wall, its door at x 3.6..4.6
      if (x > 5.2) v = OccupancyMap::kUnknownCell;
    }
  }
  s.map = SceneMap{"maps/kitchen.yaml", UnknownCells::Occupied, map};
  return s;
}

TEST(SessionOnAMap, TheMapIsComputedOnceAndEveryStageEqualsItsFullRecomputation) {
  Session session(caseStudyOnAMap(), test::syntheticCatalog());
  session.result();
  EXPECT_EQ(session.lastRecomputed().staticMap, 1);
  expectEqualsFullRecomputation(session);
  // The wall is an obstacle of certainty 1 and blocks travel, the door does not.
  const GridGeometry& world = session.world();
  const Index2 wall = *world.cellOf(Vector2(2.0, 2.65));
  const Index2 door = *world.cellOf(Vector2(4.1, 2.65));
  EXPECT_EQ(session.occupancy().at(wall.x(), wall.y()), 1.0f);
  EXPECT_EQ(session.blocked().at(wall.x(), wall.y()), 1.0f);
  EXPECT_EQ(session.occupancy().at(door.x(), door.y()), 0.0f);
  EXPECT_EQ(session.blocked().at(door.x(), door.y()), 0.0f);
  const Index2 unknown = *world.cellOf(Vector2(5.3, 1.0));
  EXPECT_EQ(session.blocked().at(unknown.x(), unknown.y()), 1.0f);

  session.moveRobot(Pose2{4.0, 3.6, -kPi / 2});
  session.result();
  EXPECT_EQ(session.lastRecomputed().staticMap, 0);
  EXPECT_EQ(session.lastRecomputed().blocked, 0);
  expectEqualsFullRecomputation(session);
  // A full step recomputes every stage of the belief but not the map's grown occupancy.
  session.invalidateAll();
  session.result();
  EXPECT_EQ(session.lastRecomputed().staticMap, 0);
  EXPECT_EQ(session.lastRecomputed().occupancy, 1);
  EXPECT_EQ(session.lastRecomputed().blocked, 1);
  EXPECT_EQ(session.lastRecomputed().travelTime, 1);
  expectEqualsFullRecomputation(session);
  Scene other = session.scene();
  other.map->unknown = UnknownCells::Free;
  EXPECT_NE(test::messageOf([&] { session.applyScene(other); }).find("session: map: a session keeps its map"),
            std::string::npos);
}

TEST(SessionOnAMap, WithObstaclesOffTheMapStillBlocksTravelAndASecondResultRecomputesNothing) {
  SessionOptions options;
  options.obstacles = false;
  Session session(caseStudyOnAMap(), test::syntheticCatalog(), options);
  session.result();
  EXPECT_EQ(session.lastRecomputed().staticMap, 1);
  const Index2 wall = *session.world().cellOf(Vector2(2.0, 2.65));
  EXPECT_EQ(session.blocked().at(wall.x(), wall.y()), 1.0f);
  EXPECT_EQ(session.occupancy().at(wall.x(), wall.y()), 0.0f);
  session.result();
  EXPECT_EQ(session.lastRecomputed().total(), 0);
}

TEST(SessionOnAMap, WithoutItsCellsTheSceneIsRefusedNamingTheMap) {
  Scene s = caseStudyOnAMap();
  s.map->cells.reset();
  s.source = "kitchen.scene.yaml";
  Session session(s, test::syntheticCatalog());
  EXPECT_NE(test::messageOf([&] { session.result(); })
                .find("kitchen.scene.yaml: map: the map 'maps/kitchen.yaml' is not loaded"),
            std::string::npos);
}

class SessionTest : public ::testing::Test {
 protected:
  SessionTest() : session(caseStudy(), test::syntheticCatalog(), optionsFor(caseStudy())) {
    session.result();
  }
  Session session;
};

// Two sessions on the same belief give bit-identical grids: the bounded search decides each grid
// at a limit of its own, however far other questions drove the shared search.
void expectSameUtilityGrids(const Session& a, const Session& b) {
  for (const SceneObject& o : a.scene().objects) {
    SCOPED_TRACE(o.name);
    EXPECT_SAME_GRID(a.utility(o.name), b.utility(o.name));
    EXPECT_SAME_GRID(a.travelSeconds(o.name), b.travelSeconds(o.name));
  }
  EXPECT_SAME_GRID(a.pairUtility(), b.pairUtility());
  EXPECT_SAME_GRID(a.pairTravelSeconds(), b.pairTravelSeconds());
}

// The kitchen in a 13 m x 12 m world, whose search is bounded (the kitchen's own 5 m x 4.5 m are
// searched completely, and a bounded search would reach most of them anyway).
SessionOptions boundedTravel() {
  SessionOptions options = optionsFor(caseStudy());
  options.world = GridGeometry::covering(-3.0, -3.5, 10.0, 8.5, 0.05);
  options.completeTravelCells = 0;
  return options;
}

TEST(SessionTravel, ACompleteSearchGivesTheFullGridsAndTheSameChoicesAsABoundedOne) {
  SessionOptions options = boundedTravel();
  options.completeTravel = true;
  Session complete(caseStudy(), test::syntheticCatalog(), options);
  Session bounded(caseStudy(), test::syntheticCatalog(), boundedTravel());
  ASSERT_GT(bounded.world().cellCount(), 50'000u);
  for (const Pose2& robot : {caseStudy().robot.pose, Pose2{1.6, 3.8, 0.5}}) {
    SCOPED_TRACE(robot.x);
    const bool first = robot.x == caseStudy().robot.pose.x;
    complete.moveRobot(robot);
    bounded.moveRobot(robot);
    const SessionResult c = complete.result();  // copies: expectEqualsFullRecomputation asks again
    const SessionResult b = bounded.result();
    if (first) expectEqualsFullRecomputation(complete);
    expectEqualsFullRecomputation(bounded);
    ASSERT_TRUE(complete.travelField()->complete());
    // The bounded search settles fewer states for the same answer.
    EXPECT_LT(b.statesSettled, c.statesSettled);
    ASSERT_EQ(b.objects.size(), c.objects.size());
    for (std::size_t k = 0; k < b.objects.size(); ++k) {
      expectSameChoice(b.objects[k].byUtility, c.objects[k].byUtility);
      expectSameChoice(b.objects[k].byProbability, c.objects[k].byProbability);
    }
    expectSameChoice(b.pair->byUtility, c.pair->byUtility);
    ASSERT_TRUE(b.plans && c.plans);
    EXPECT_EQ(b.plans->best, c.plans->best);
    for (int k = 0; k < kPlanCount; ++k) EXPECT_EQ(b.plans->plans[k].utility, c.plans->plans[k].utility);
  }
}

TEST(SessionTravel, BoundedGridsDoNotDependOnHowFarEarlierQuestionsDroveTheSearch) {
  Session session(caseStudy(), test::syntheticCatalog(), boundedTravel());
  session.result();
  // A sharper estimate of obj1 recomputes its place on the robot's search as the plans left it.
  const SceneObject& o = *session.scene().findObject("obj1");
  session.setObjectEstimate("obj1", o.position + Vector2(0.02, 0.0), o.yaw, o.covariance * 0.25);
  session.result();
  EXPECT_EQ(session.lastRecomputed().travelTime, 0);
  Session fresh(session.scene(), test::syntheticCatalog(), boundedTravel());
  fresh.result();
  expectSameUtilityGrids(session, fresh);
  expectEqualsFullRecomputation(session);
  EXPECT_FALSE(session.travelField()->complete());
}

TEST_F(SessionTest, FirstResultComputesEveryStageOnceAndEqualsFullRecomputation) {
  const SessionCounters& c = session.lastRecomputed();
  EXPECT_EQ(c.objectArplaces, 2);
  EXPECT_EQ(c.occupancy, 1);
  EXPECT_EQ(c.repeller, 1);
  EXPECT_EQ(c.combined, 2);
  EXPECT_EQ(c.twoObject, 1);
  EXPECT_EQ(c.pairCombined, 1);
  EXPECT_EQ(c.blocked, 1);
  EXPECT_EQ(c.travelTime, 1);
  EXPECT_EQ(c.utility, 3);
  EXPECT_EQ(c.planInputs, 3);
  EXPECT_EQ(c.plans, 1);
  EXPECT_EQ(session.pairObjects(), (std::vector<std::string>{"obj1", "obj2"}));
  const SessionResult& r = session.result();
  ASSERT_EQ(r.objects.size(), 2u);
  EXPECT_TRUE(r.objects[0].byUtility.found);
  EXPECT_TRUE(r.objects[1].byUtility.found);
  ASSERT_TRUE(r.plans.has_value());
  EXPECT_TRUE(r.plans->best.has_value());
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, InvalidateAllRecomputesEverythingToTheSameResult) {
  const SessionCounters first = session.lastRecomputed();
  const Grid before = session.pairUtility();
  session.invalidateAll();
  session.result();
  EXPECT_EQ(session.lastRecomputed(), first);
  EXPECT_SAME_GRID(session.pairUtility(), before);
}

TEST_F(SessionTest, NoUpdateRecomputesNothing) {
  session.result();
  EXPECT_EQ(session.lastRecomputed().total(), 0);
  session.moveRobot(session.scene().robot.pose);  // the same pose
  session.result();
  EXPECT_EQ(session.lastRecomputed().total(), 0);
}

TEST_F(SessionTest, RobotMoveRecomputesOnlyTravelTimeUtilitiesAndPlans) {
  session.moveRobot(Pose2{3.9, 2.9, -kPi / 2});
  session.result();
  SessionCounters expected;
  expected.travelTime = 1;
  expected.utility = 3;
  expected.plans = 1;
  EXPECT_EQ(session.lastRecomputed(), expected);
  expectEqualsFullRecomputation(session);
}

// The runs from the first places of C and D stop early (plans.hpp); the second places must be the
// choice on a complete field from the first place, bit for bit, whatever the weight of time.
TEST_F(SessionTest, SecondGraspPlacesEqualTheChoiceOnACompleteFieldFromTheFirstPlace) {
  int checked = 0;
  for (const double wT : {0.0, 0.02, 0.1, 0.5, 2.0}) {
    for (const Pose2& robot : {Pose2{4.2, 3.2, -3.0 * kPi / 4.0}, Pose2{1.8, 3.6, 0.0}, Pose2{4.9, 1.2, 2.0}}) {
      TaskWeights w = session.scene().task;
      w.wTime = wT;
      session.setWeights(w);
      session.moveRobot(robot);
      const SessionResult& r = session.result();
      ASSERT_TRUE(r.plans.has_value());
      for (const PlanKind kind : {PlanKind::C, PlanKind::D}) {
        const PlanEvaluation& e = r.plans->plan(kind);
        if (!e.feasible) continue;
        const PlanStep& first = e.steps[0];
        const PlanStep& second = e.steps[1];
        const std::string& name = session.pairObjects()[static_cast<std::size_t>(second.objects[0])];
        const PlanObject o = makePlanObject(name, session.objectArplace(name), &session.occupancy(), nullptr);
        const GraspPlaceGrid& g = o.byArm(second.arms[0]);
        const TravelTimeField from = computeTravelTime(session.blocked(), first.place, MotionModel{});
        ASSERT_TRUE(from.complete());
        const PlaceChoice c = bestByUtilityFrom(from, g.probability, g.requiredYaw, w, EnergyModel{});
        ASSERT_TRUE(c.found);
        EXPECT_EQ(c.ix, second.ix) << toString(kind) << " wT " << wT;
        EXPECT_EQ(c.iy, second.iy) << toString(kind) << " wT " << wT;
        EXPECT_EQ(c.utility, second.utility) << toString(kind) << " wT " << wT;
        EXPECT_EQ(from.costTo(c.ix, c.iy, c.yaw).seconds, second.driveSeconds);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 20);
}

TEST_F(SessionTest, PlanFieldsAreReusedWhileTheWorldStaysAndTheResultIsUnchanged) {
  const TwoObjectPlans before = *session.result().plans;
  // Moving away and back: the plans' fields from the put-down pose and the first places are reused.
  session.moveRobot(Pose2{3.9, 2.9, -kPi / 2});
  session.result();
  session.moveRobot(caseStudy().robot.pose);
  const TwoObjectPlans& back = *session.result().plans;
  EXPECT_LT(back.dijkstraRuns, before.dijkstraRuns);
  for (int k = 0; k < kPlanCount; ++k) {
    EXPECT_EQ(back.plans[static_cast<std::size_t>(k)].utility, before.plans[static_cast<std::size_t>(k)].utility);
    EXPECT_EQ(back.plans[static_cast<std::size_t>(k)].seconds, before.plans[static_cast<std::size_t>(k)].seconds);
  }
  // A new obstacle changes the mask: every field is computed again, as in a new session.
  session.addObstacle(Obstacle{"box", Pose2{2.0, 3.5, 0.0}, 0.3, 0.3, std::nullopt});
  const TwoObjectPlans& boxed = *session.result().plans;
  Session fresh(session.scene(), test::syntheticCatalog());
  const TwoObjectPlans& reference = *fresh.result().plans;
  EXPECT_EQ(boxed.dijkstraRuns, reference.dijkstraRuns);
  for (int k = 0; k < kPlanCount; ++k)
    EXPECT_EQ(boxed.plans[static_cast<std::size_t>(k)].utility, reference.plans[static_cast<std::size_t>(k)].utility);
}

TEST_F(SessionTest, RobotEstimateWithNewCovarianceRecomputesTheArplacesButNotTheTravelTime) {
  RobotEstimate robot = session.scene().robot;
  robot.covariance = Vector3(0.0004, 0.0004, 0.0).asDiagonal();
  session.setRobotEstimate(robot);
  session.result();
  const SessionCounters& c = session.lastRecomputed();
  EXPECT_EQ(c.objectArplaces, 2);
  EXPECT_EQ(c.twoObject, 1);
  EXPECT_EQ(c.travelTime, 0);
  EXPECT_EQ(c.blocked, 0);
  EXPECT_EQ(c.occupancy, 0);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, RobotWithParticlesRecomputesArplacesWhenItMoves) {
  RobotEstimate robot = session.scene().robot;
  robot.covariance = Matrix3::Zero();
  robot.particles = {{robot.pose.translation() + Vector2(0.03, 0.0), 1.0},
                     {robot.pose.translation() - Vector2(0.03, 0.0), 1.0}};
  session.setRobotEstimate(robot);
  session.result();
  robot.pose = Pose2{4.0, 3.0, kPi};  // the particles stay: their offsets from the mean change
  session.setRobotEstimate(robot);
  session.result();
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 2);
  EXPECT_EQ(session.lastRecomputed().travelTime, 1);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, SharperObjectEstimateRecomputesOnlyThatObject) {
  session.setObjectEstimate("obj1", Vector2(2.95, 1.52), std::nullopt, Vector3(0.0025, 0.0025, 0.0).asDiagonal());
  session.result();
  SessionCounters expected;
  expected.objectArplaces = 1;
  expected.combined = 1;
  expected.twoObject = 1;
  expected.pairCombined = 1;
  expected.utility = 2;  // obj1 and the pair
  expected.planInputs = 2;  // obj1's plan grids and the two-object place
  expected.plans = 1;
  EXPECT_EQ(session.lastRecomputed(), expected);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, TypeBeliefChangeRecomputesOnlyThatObject) {
  session.setObjectTypes("obj1", {{"cup", 1.0}});
  session.result();
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 1);
  EXPECT_EQ(session.lastRecomputed().occupancy, 0);
  EXPECT_EQ(session.lastRecomputed().travelTime, 0);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, NewObstacleNeverResamplesObjectPoses) {
  session.addObstacle(Obstacle{"chair", Pose2{2.3, 1.8, 0.0}, 0.45, 0.45, Matrix2::Identity() * 0.0004});
  session.result();
  SessionCounters expected;
  expected.occupancy = 1;
  expected.blocked = 1;
  expected.travelTime = 1;
  expected.combined = 2;
  expected.pairCombined = 1;
  expected.utility = 3;
  expected.planInputs = 3;
  expected.plans = 1;
  EXPECT_EQ(session.lastRecomputed(), expected);
  expectEqualsFullRecomputation(session);

  session.moveObstacle("chair", Pose2{2.25, 2.2, 0.3});
  session.result();
  EXPECT_EQ(session.lastRecomputed(), expected);
  expectEqualsFullRecomputation(session);

  session.removeObstacle("chair");
  session.result();
  EXPECT_EQ(session.lastRecomputed(), expected);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, ObstacleCovarianceOnlyKeepsThePassability) {
  session.moveObstacle("worktable", Pose2{3.6, 0.45, 0.0}, Matrix2::Identity() * 0.0025);
  session.result();
  EXPECT_EQ(session.lastRecomputed().occupancy, 1);
  EXPECT_EQ(session.lastRecomputed().blocked, 0);
  EXPECT_EQ(session.lastRecomputed().travelTime, 0);
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 0);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, TableCovarianceRecomputesTheObstacleGridAndItsObjectsButNotThePassability) {
  Table table = session.scene().tables[0];
  table.covariance = Matrix2::Identity() * 0.0004;  // 7.4: sigma 0.06 m -> 0.02 m
  session.setTable(table);
  session.result();
  EXPECT_EQ(session.lastRecomputed().occupancy, 1);
  EXPECT_EQ(session.lastRecomputed().blocked, 0);
  EXPECT_EQ(session.lastRecomputed().travelTime, 0);
  // Both objects stand on it: their pose relative to its edges is as uncertain as the edges.
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 2);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, MovedTableRecomputesItsObjectsAndThePassability) {
  Table table = session.scene().tables[0];
  table.pose = Pose2{3.12, 1.69, kPi / 2};
  session.setTable(table);
  session.result();
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 2);
  EXPECT_EQ(session.lastRecomputed().blocked, 1);
  EXPECT_EQ(session.lastRecomputed().travelTime, 1);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, FailureRecomputesRepellerAndWhatFollowsOnly) {
  const PlaceChoice before = session.result().objects[0].byUtility;
  session.recordFailure(Vector2(before.x, before.y));
  const SessionResult& r = session.result();
  SessionCounters expected;
  expected.repeller = 1;
  expected.combined = 2;
  expected.pairCombined = 1;
  expected.utility = 3;
  expected.planInputs = 3;
  expected.plans = 1;
  EXPECT_EQ(session.lastRecomputed(), expected);
  // The repeller moves the proposed place away from the failed one (5.8).
  EXPECT_FALSE(r.objects[0].byUtility.ix == before.ix && r.objects[0].byUtility.iy == before.iy);
  expectEqualsFullRecomputation(session);
  session.clearFailures();
  session.result();
  EXPECT_EQ(session.lastRecomputed(), expected);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, WeightsRecomputeUtilitiesOnlyUnlessTheArmsChange) {
  TaskWeights w = session.scene().task;
  w.wTime = 0.3;
  session.setWeights(w);
  session.result();
  SessionCounters expected;
  expected.utility = 3;
  expected.plans = 1;
  EXPECT_EQ(session.lastRecomputed(), expected);
  expectEqualsFullRecomputation(session);

  w.arms = {Arm::Right};
  session.setWeights(w);
  session.result();
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 2);
  EXPECT_EQ(session.lastRecomputed().travelTime, 0);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, AddedAndRemovedObjects) {
  SceneObject o3;
  o3.name = "obj3";
  o3.table = "kitchen_table";
  o3.position = Vector2(3.3, 2.1);
  o3.yaw = -kPi / 2;
  o3.covariance = Vector3(0.0009, 0.0009, 0.0225).asDiagonal();
  o3.types = {{"cup", 1.0}};
  session.addObject(o3);
  session.result();
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 1);
  EXPECT_EQ(session.lastRecomputed().twoObject, 0);  // the pair stays obj1, obj2
  EXPECT_EQ(session.lastRecomputed().travelTime, 0);
  expectEqualsFullRecomputation(session);

  session.removeObject("obj1");  // the pair becomes obj2, obj3
  session.result();
  EXPECT_EQ(session.pairObjects(), (std::vector<std::string>{"obj2", "obj3"}));
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 0);
  EXPECT_EQ(session.lastRecomputed().twoObject, 1);
  expectEqualsFullRecomputation(session);

  session.removeObject("obj2");  // one object: no pair, no plans
  const SessionResult& r = session.result();
  EXPECT_FALSE(r.pair.has_value());
  EXPECT_FALSE(r.plans.has_value());
  EXPECT_EQ(session.lastRecomputed().total(), 0);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, PutDownPlaceTurnsPlansOnAndOff) {
  session.setPutDown(std::nullopt);
  EXPECT_FALSE(session.result().plans.has_value());
  session.setPutDown(Pose2{4.6, 3.8, kPi / 2});
  const SessionResult& r = session.result();
  ASSERT_TRUE(r.plans.has_value());
  EXPECT_EQ(session.lastRecomputed().plans, 1);
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 0);
  expectEqualsFullRecomputation(session);
}

TEST_F(SessionTest, BadUpdatesThrowAndLeaveTheBeliefUnchanged) {
  const Scene before = session.scene();
  EXPECT_THROW(session.moveRobot(Pose2{std::nan(""), 3.0, 0.0}), InvalidInput);
  EXPECT_THROW(session.setObjectTypes("nothing", {{"cup", 1.0}}), InvalidInput);
  EXPECT_THROW(session.setObjectTypes("obj1", {{"cup", 0.3}}), InvalidInput);
  EXPECT_THROW(session.setObjectTypes("obj1", {{"teapot", 1.0}}), InvalidInput);
  EXPECT_THROW(session.setObjectEstimate("obj1", Vector2(9.0, 9.0), std::nullopt, Matrix3::Zero()), InvalidInput);
  EXPECT_THROW(session.addObstacle(Obstacle{"worktable", Pose2{}, 1.0, 1.0, std::nullopt}), InvalidInput);
  EXPECT_THROW(session.removeObstacle("sofa"), InvalidInput);
  EXPECT_THROW(session.removeObject("sofa"), InvalidInput);
  EXPECT_THROW(session.recordFailure(Vector2(std::nan(""), 0.0)), InvalidInput);
  TaskWeights w;
  w.wTime = -1.0;
  EXPECT_THROW(session.setWeights(w), InvalidInput);
  EXPECT_EQ(session.scene().objects[0].types, before.objects[0].types);
  EXPECT_EQ(session.scene().obstacles.size(), before.obstacles.size());
  session.result();
  EXPECT_EQ(session.lastRecomputed().total(), 0);
}

TEST_F(SessionTest, ApplySceneFindsTheUpdatesOfTheNextBelief) {
  Scene next = session.scene();
  next.robot.pose = Pose2{3.8, 3.0, kPi};
  next.obstacles.push_back(Obstacle{"chair", Pose2{2.2, 1.85, 0.0}, 0.45, 0.45, Matrix2::Identity() * 0.0004});
  session.applyScene(next);
  session.result();
  // A robot move and a new obstacle: no object pose is resampled.
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 0);
  EXPECT_EQ(session.lastRecomputed().occupancy, 1);
  EXPECT_EQ(session.lastRecomputed().travelTime, 1);
  expectEqualsFullRecomputation(session);

  next.objects[1].types = {{"cup", 1.0}};
  next.objects[0].covariance = Vector3(0.0025, 0.0025, 0.0).asDiagonal();
  std::swap(next.objects[0], next.objects[1]);  // a new order: the pair becomes obj2, obj1
  next.failures.push_back(Vector2(2.3, 1.5));
  next.task.wTime = 0.2;
  session.applyScene(next);
  session.result();
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 2);
  EXPECT_EQ(session.lastRecomputed().travelTime, 0);
  EXPECT_EQ(session.pairObjects(), (std::vector<std::string>{"obj2", "obj1"}));
  expectEqualsFullRecomputation(session);

  next.obstacles.erase(next.obstacles.begin());  // the worktable goes
  next.failures.clear();
  next.objects.pop_back();
  session.applyScene(next);
  session.result();
  EXPECT_EQ(session.lastRecomputed().objectArplaces, 0);
  expectEqualsFullRecomputation(session);

  session.applyScene(next);  // the same belief again
  session.result();
  EXPECT_EQ(session.lastRecomputed().total(), 0);

  Scene other = next;
  other.samples.seed = 9;
  EXPECT_THROW(session.applyScene(other), InvalidInput);
  other = next;
  other.grid.resolution = 0.1;
  EXPECT_THROW(session.applyScene(other), InvalidInput);
  other = next;
  other.tables[0].name = "counter";
  other.objects[0].table = "counter";
  EXPECT_THROW(session.applyScene(other), InvalidInput);
}

TEST(SessionConstruction, RejectsABadPairOrPlace) {
  SessionOptions o;
  o.pair = {"obj1", "obj1"};
  EXPECT_THROW(Session(caseStudy(), test::syntheticCatalog(), o), InvalidInput);
  o.pair = {"obj1", "nothing"};
  EXPECT_THROW(Session(caseStudy(), test::syntheticCatalog(), o), InvalidInput);
  o.pair.clear();
  o.places = std::vector<std::string>{"obj1", "nothing"};
  EXPECT_THROW(Session(caseStudy(), test::syntheticCatalog(), o), InvalidInput);
}

// Outside the world grid the travel time is unknown: the places are the cells of highest
// probability, without utility and plans, until the robot is back inside.
TEST(SessionConstruction, ARobotOutsideTheGridHasPlacesByProbabilityOnly) {
  Scene s = caseStudy();
  const Pose2 inside = s.robot.pose;
  s.robot.pose = Pose2{0.0, 0.0, 0.0};
  s.grid.bounds = std::array<double, 4>{1.4, 0.2, 5.4, 4.2};
  Session session(s, test::syntheticCatalog());
  const SessionResult& r = session.result();
  EXPECT_EQ(session.travelField(), nullptr);
  EXPECT_EQ(r.recomputed.travelTime, 0);
  EXPECT_FALSE(r.plans.has_value());
  ASSERT_EQ(r.objects.size(), 2u);
  for (const SessionObjectPlace& place : r.objects) {
    SCOPED_TRACE(place.object);
    EXPECT_FALSE(place.byUtility.found);
    ASSERT_TRUE(place.best.found);
    const CellValue m = argmaxDeepest(session.combined(place.object));
    const Vector2 c = session.world().cellCentre(m.ix, m.iy);
    EXPECT_EQ(place.best.x, c.x());
    EXPECT_EQ(place.best.y, c.y());
    EXPECT_EQ(place.best.p, m.value);
    EXPECT_EQ(place.best.p, place.pMax);
  }
  session.moveRobot(inside);
  const SessionResult& back = session.result();
  EXPECT_EQ(back.recomputed.travelTime, 1);
  EXPECT_EQ(back.recomputed.objectArplaces, 0);
  EXPECT_TRUE(back.plans.has_value());
  for (const SessionObjectPlace& place : back.objects) EXPECT_TRUE(place.byUtility.found) << place.object;
}

TEST(SessionConstruction, ExplicitPairIsUsed) {
  SessionOptions o;
  o.pair = {"obj2", "obj1"};
  Session session(caseStudy(), test::syntheticCatalog(), o);
  const SessionResult& r = session.result();
  ASSERT_TRUE(r.pair.has_value());
  EXPECT_EQ(r.pair->first, "obj2");
  ASSERT_TRUE(r.plans.has_value());
  EXPECT_EQ(r.plans->objects[0], "obj2");
  expectEqualsFullRecomputation(session);
}

TEST(TwoObjectRequiredYaw, NanWhereThereIsNoScheme) {
  TwoObjectArplace two;
  const GridGeometry g = GridGeometry::covering(0.0, 0.0, 0.1, 0.05, 0.05);
  two.probability.reset(g, 0.0f);
  two.scheme = {GraspScheme::None, GraspScheme::RL};
  two.yaw = {1.0, 0.5};
  const Grid y = twoObjectRequiredYaw(two);
  EXPECT_TRUE(std::isnan(y.at(0, 0)));
  EXPECT_FLOAT_EQ(y.at(1, 0), 0.5f);
}

}  // namespace
}  // namespace arplace
