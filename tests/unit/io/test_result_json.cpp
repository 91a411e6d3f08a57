// JSON of query results (docs/design.md §6 `query --json`).
#include "arplace/io/result_json.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <limits>

namespace arplace {
namespace {

QueryReport sampleReport(bool twoObjects) {
  QueryReport r;
  r.object = twoObjects ? "a,b" : "a";
  r.objects = twoObjects ? std::vector<std::string>{"a", "b"} : std::vector<std::string>{"a"};
  r.best.found = true;
  r.best.x = 2.375;
  r.best.y = 1.725;
  r.best.yaw = 0.0;
  r.best.p = 0.6;
  r.best.source = {"cup", "side", Arm::Right, "kitchen_table", 2, 0.0};
  r.pMax = 0.6;
  r.utility = 18.0;
  r.diagnosis = "ok";
  r.obstacles = {2, 0.25, 0.1, 0.7, 0.75};
  r.repeller.radius = 0.25;
  r.repeller.failures = {Vector2(1.0, 2.0)};
  r.repeller.factorAtBest = 0.9;
  r.timingMs = {{"overall", 1.0}};
  if (twoObjects) {
    r.scheme = "RL";
    r.parts = {{"a", r.best.source, 0.8, 0.9}, {"b", {"glass", "top", Arm::Left, "kitchen_table", 2, 0.0}, 0.75, 0.85}};
  }
  return r;
}

TEST(ResultJson, OneObjectHasTheContractFieldsAndObstacleAndRepellerInfo) {
  const nlohmann::json j = nlohmann::json::parse(io::queryReportToJson(sampleReport(false)));
  for (const char* k : {"x", "y", "yaw", "p", "utility", "arm", "edge", "grasp", "scheme"}) EXPECT_TRUE(j["best"].contains(k)) << k;
  EXPECT_TRUE(j["best"]["scheme"].is_null());
  EXPECT_FALSE(j["best"].contains("objects"));
  EXPECT_EQ(j["best"]["arm"], "right");
  EXPECT_EQ(j["diagnosis"], "ok");
  EXPECT_DOUBLE_EQ(j["obstacles"]["p_occupied_at_best"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["obstacles"]["robot_radius"].get<double>(), 0.25);
  EXPECT_EQ(j["repeller"]["failures"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["repeller"]["failures"][0][1].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["repeller"]["factor_at_best"].get<double>(), 0.9);
  EXPECT_TRUE(j["timing_ms"].contains("overall"));
  EXPECT_EQ(j["objects"].size(), 1u);
}

TEST(ResultJson, TwoObjectsCarryTheSchemeAndEachObjectsGrasp) {
  const nlohmann::json j = nlohmann::json::parse(io::queryReportToJson(sampleReport(true)));
  EXPECT_EQ(j["best"]["scheme"], "RL");
  ASSERT_EQ(j["best"]["objects"].size(), 2u);
  EXPECT_EQ(j["best"]["objects"][1]["object"], "b");
  EXPECT_EQ(j["best"]["objects"][1]["arm"], "left");
  EXPECT_EQ(j["best"]["objects"][1]["grasp"], "top");
  EXPECT_DOUBLE_EQ(j["best"]["objects"][0]["p_single_max"].get<double>(), 0.9);
  EXPECT_EQ(j["object"], "a,b");
  EXPECT_EQ(j["objects"][1], "b");
}

TEST(ResultJson, NoPlaceGivesNulls) {
  QueryReport r = sampleReport(false);
  r.best = BestPlace{};
  r.utility.reset();
  const nlohmann::json j = nlohmann::json::parse(io::queryReportToJson(r));
  EXPECT_FALSE(j["best"]["found"].get<bool>());
  for (const char* k : {"arm", "edge", "grasp", "utility", "scheme"}) EXPECT_TRUE(j["best"][k].is_null()) << k;
}


PlaceChoice choice(double x, double y, double p, double u, double t) {
  PlaceChoice c;
  c.found = true;
  c.ix = 3;
  c.iy = 4;
  c.x = x;
  c.y = y;
  c.yaw = 1.5;
  c.p = p;
  c.utility = u;
  c.seconds = t;
  c.joules = std::numeric_limits<double>::quiet_NaN();
  return c;
}

TEST(ResultJson, UtilityFieldsBesideTheContractFields) {
  QueryReport r = sampleReport(false);
  r.byUtility = choice(2.375, 1.725, 0.6, 13.5, 45.0);
  r.byProbability = choice(2.0, 1.0, 0.7, -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::infinity());
  r.utility = 13.5;
  r.weights.wTime = 0.1;
  const nlohmann::json j = nlohmann::json::parse(io::queryReportToJson(r));
  EXPECT_DOUBLE_EQ(j["u_star"].get<double>(), 13.5);
  EXPECT_DOUBLE_EQ(j["best"]["utility"].get<double>(), 13.5);
  EXPECT_DOUBLE_EQ(j["best"]["travel_s"].get<double>(), 45.0);
  EXPECT_TRUE(j["best"]["energy_j"].is_null());  // not computed (NaN)
  EXPECT_TRUE(j["best_by_utility"]["found"].get<bool>());
  EXPECT_DOUBLE_EQ(j["best_by_utility"]["travel_s"].get<double>(), 45.0);
  EXPECT_DOUBLE_EQ(j["best_by_probability"]["p"].get<double>(), 0.7);
  EXPECT_TRUE(j["best_by_probability"]["utility"].is_null());   // -inf
  EXPECT_TRUE(j["best_by_probability"]["travel_s"].is_null());  // unreachable
  EXPECT_DOUBLE_EQ(j["weights"]["w_time"].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["weights"]["manipulation_s"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(j["weights"]["two_object_threshold"].get<double>(), 0.85);
  EXPECT_FALSE(j.contains("plans"));
  EXPECT_FALSE(j.contains("utility_note"));
  // Without utility the choice objects are there with nulls.
  const nlohmann::json k = nlohmann::json::parse(io::queryReportToJson(sampleReport(false)));
  EXPECT_FALSE(k["best_by_utility"]["found"].get<bool>());
  EXPECT_TRUE(k["best_by_utility"]["x"].is_null());
  EXPECT_TRUE(k["best"]["travel_s"].is_null());
}

TEST(ResultJson, PlansAreAnArrayAThroughEWithTheirStepsAndTheChoice) {
  QueryReport r = sampleReport(true);
  TwoObjectPlans plans;
  plans.objects = {"a", "b"};
  for (int k = 0; k < kPlanCount; ++k) plans.plans[static_cast<std::size_t>(k)].kind = static_cast<PlanKind>(k);
  PlanEvaluation& e = plans.plans[4];
  e.feasible = true;
  e.p = {0.847, 0.718};
  e.arm = {Arm::Right, Arm::Left};
  e.driveSeconds = 93.8;
  e.manipulationSeconds = 40.0;
  e.seconds = 133.8;
  e.joules = 1000.0;
  e.utility = 33.6;
  PlanStep grasp;
  grasp.kind = PlanStepKind::GraspBoth;
  grasp.objects = {0, 1};
  grasp.arms = {Arm::Right, Arm::Left};
  grasp.p = {0.847, 0.718};
  grasp.place = Pose2{2.35, 1.80, 1.5708};
  grasp.driveSeconds = 53.9;
  grasp.manipulationSeconds = 20.0;
  grasp.utility = 12.9;
  PlanStep put;
  put.kind = PlanStepKind::PutBoth;
  put.objects = {0, 1};
  put.place = Pose2{5.0, 0.8, -1.5708};
  put.driveSeconds = 39.9;
  put.manipulationSeconds = 20.0;
  put.utility = std::numeric_limits<double>::quiet_NaN();
  e.steps = {grasp, put};
  plans.plans[0].note = "no reachable place to grasp a";
  plans.best = PlanKind::E;
  plans.byThreshold = PlanKind::C;
  plans.twoObjectP = 0.608;
  r.plans = plans;
  const nlohmann::json j = nlohmann::json::parse(io::queryReportToJson(r));
  ASSERT_TRUE(j["plans"].is_array());
  ASSERT_EQ(j["plans"].size(), 5u);
  EXPECT_EQ(j["plans"][0]["plan"], "A");
  EXPECT_FALSE(j["plans"][0]["feasible"].get<bool>());
  EXPECT_TRUE(j["plans"][0]["utility"].is_null());
  EXPECT_TRUE(j["plans"][0]["arms"].is_null());
  EXPECT_EQ(j["plans"][0]["note"], "no reachable place to grasp a");
  const nlohmann::json& pe = j["plans"][4];
  EXPECT_EQ(pe["plan"], "E");
  EXPECT_EQ(pe["description"], "grasp a and b from one place | put both");
  EXPECT_DOUBLE_EQ(pe["seconds"].get<double>(), 133.8);
  EXPECT_DOUBLE_EQ(pe["utility"].get<double>(), 33.6);
  EXPECT_DOUBLE_EQ(pe["p"][1].get<double>(), 0.718);
  EXPECT_EQ(pe["arms"][1], "left");
  ASSERT_EQ(pe["steps"].size(), 2u);
  EXPECT_EQ(pe["steps"][0]["action"], "grasp_both");
  EXPECT_EQ(pe["steps"][0]["objects"][1], "b");
  EXPECT_DOUBLE_EQ(pe["steps"][0]["drive_s"].get<double>(), 53.9);
  EXPECT_EQ(pe["steps"][1]["action"], "put_both");
  EXPECT_TRUE(pe["steps"][1]["utility"].is_null());
  EXPECT_EQ(j["plan_choice"]["by_utility"], "E");
  EXPECT_EQ(j["plan_choice"]["by_threshold"], "C");
  EXPECT_DOUBLE_EQ(j["plan_choice"]["two_object_p"].get<double>(), 0.608);
}


SessionResult sampleSessionResult(bool pair, bool found) {
  SessionResult r;
  SessionObjectPlace o;
  o.object = "a";
  o.best.found = found;
  o.best.x = 2.375;
  o.best.y = 1.725;
  o.best.p = 0.6;
  o.source = {"cup", "side", Arm::Right, "kitchen_table", 2, 0.0};
  o.byUtility.found = found;
  o.byUtility.utility = 14.5f;
  o.byUtility.seconds = std::numeric_limits<float>::infinity();  // not finite: null
  o.pMax = 0.6;
  o.basicMax = 0.7;
  r.objects = {o};
  if (pair) {
    SessionPairPlace p;
    p.first = "a";
    p.second = "b";
    p.best.found = found;
    p.best.x = 2.4;
    p.best.p = 0.5;
    p.scheme = GraspScheme::RL;
    p.firstSource = o.source;
    p.secondSource = {"glass", "top", Arm::Left, "kitchen_table", 2, 0.0};
    p.pFirst = 0.8;
    p.pSecond = 0.7;
    p.firstAloneMax = 0.9;
    p.secondAloneMax = 0.85;
    r.pair = p;
  }
  r.recomputed.objectArplaces = 1;
  r.recomputed.travelTime = 1;
  r.statesSettled = 1234;
  r.refreshMs = 2.5;
  r.stageMs = {{"arplaces", 1.5}};
  return r;
}

TEST(SessionResultJson, PlacesWithTheQueryKeysAndWhatWasRecomputed) {
  const nlohmann::json j = nlohmann::json::parse(io::sessionResultToJson(sampleSessionResult(true, true)));
  ASSERT_EQ(j["objects"].size(), 1u);
  const nlohmann::json& best = j["objects"][0]["best"];
  EXPECT_EQ(best["x"], 2.375);
  EXPECT_EQ(best["arm"], "right");
  EXPECT_EQ(best["edge"], 2);
  EXPECT_EQ(best["utility"], 14.5);
  EXPECT_TRUE(best["travel_s"].is_null());  // +inf
  EXPECT_EQ(j["objects"][0]["p_basic_max"], 0.7);
  EXPECT_EQ(j["pair"]["best"]["scheme"], "RL");
  EXPECT_EQ(j["pair"]["best"]["objects"][1]["object"], "b");
  EXPECT_EQ(j["pair"]["best"]["objects"][1]["arm"], "left");
  EXPECT_EQ(j["pair"]["best"]["objects"][0]["p_single_max"], 0.9);
  EXPECT_TRUE(j["plans"].is_null());
  EXPECT_EQ(j["recomputed"]["object_arplaces"], 1);
  EXPECT_EQ(j["recomputed"]["travel_time"], 1);
  EXPECT_EQ(j["recomputed"]["occupancy"], 0);
  EXPECT_EQ(j["states_settled"], 1234);
  EXPECT_EQ(j["stage_ms"]["arplaces"], 1.5);
}

TEST(SessionResultJson, APlaceNotFoundHasNullCoordinatesAndNoPairIsNull) {
  const nlohmann::json j = nlohmann::json::parse(io::sessionResultToJson(sampleSessionResult(false, false)));
  const nlohmann::json& best = j["objects"][0]["best"];
  EXPECT_EQ(best["found"], false);
  for (const char* k : {"x", "y", "yaw", "p", "utility", "arm", "edge"}) EXPECT_TRUE(best[k].is_null()) << k;
  EXPECT_TRUE(j["pair"].is_null());
}

}  // namespace
}  // namespace arplace
