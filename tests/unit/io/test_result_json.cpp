// JSON of query results (DESIGN.md §6 `query --json`).
#include "arplace/io/result_json.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace arplace
