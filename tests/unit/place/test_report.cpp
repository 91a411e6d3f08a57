// The whole query pipeline (answerQuery): stages, layers in order, report fields.
#include "arplace/place/report.hpp"

#include "arplace/error.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

namespace arplace {
namespace {

using testing::kitchen;
using testing::syntheticCatalog;

Scene sceneWithChairAndFailure() {
  Scene s = kitchen(Pose2{3.0, 2.0, 0.0}, 0.0, -0.2, 0.0);
  s.obstacles.push_back({"chair", Pose2{2.5, 1.2, 0.0}, 0.45, 0.45, Matrix2::Identity() * 0.0016});
  s.failures.push_back(Vector2(3.3, 1.0));
  return s;
}

std::vector<std::string> names(const std::vector<Layer>& layers) {
  std::vector<std::string> out;
  for (const Layer& l : layers) out.push_back(l.name);
  return out;
}

TEST(AnswerQuery, TheFinalGridIsTheBasicOneTimesFreeSpaceTimesTheRepeller) {
  const ModelCatalog catalog = syntheticCatalog();
  const Scene s = sceneWithChairAndFailure();
  const GridGeometry world = sceneGridGeometry(s);
  AnswerOptions options;
  options.diagnose = false;
  const QueryAnswer a = answerQuery(s, catalog, {"cup"}, world, options);
  Grid repeller(world);
  repellerGrid(s.failures, options.repellerOptions, repeller);
  const Grid occupancy = obstacleProbability(s, world, ObstacleOptions{});
  const ObjectArplace plain = computeObjectArplace(s, catalog, s.objects[0], world);
  EXPECT_EQ(maxAbsDifference(a.basic, plain.probability), 0.0);
  EXPECT_LT(maxAbsDifference(a.occupancy, occupancy), 1e-7);
  for (std::size_t i = 0; i < a.probability.data().size(); ++i)
    ASSERT_NEAR(a.probability.data()[i], plain.probability.data()[i] * (1.0f - occupancy.data()[i]) * repeller.data()[i], 1e-6);
  const QueryReport& r = a.report;
  ASSERT_TRUE(r.best.found);
  EXPECT_NEAR(r.pMax, argmax(a.probability).value, 1e-7);
  EXPECT_DOUBLE_EQ(r.best.p, r.pMax);                       // w_time = w_energy = 0
  EXPECT_NEAR(*r.utility, r.best.p * s.task.wSuccess, 1e-9);
  EXPECT_EQ(r.obstacles.shapes, 2);
  EXPECT_DOUBLE_EQ(r.obstacles.robotRadius, catalog.robotRadius);
  EXPECT_NEAR(r.obstacles.basicMax, argmax(plain.probability).value, 1e-7);
  EXPECT_EQ(r.repeller.failures.size(), 1u);
  EXPECT_TRUE(r.scheme.empty());
  EXPECT_TRUE(r.parts.empty());
  for (const char* k : {"arplace", "obstacles", "repeller", "overall"}) EXPECT_TRUE(r.timingMs.count(k)) << k;
  // Switching stages off.
  options.obstacles = false;
  options.repeller = false;
  const QueryAnswer b = answerQuery(s, catalog, {"cup"}, world, options);
  EXPECT_EQ(maxAbsDifference(b.probability, plain.probability), 0.0);
}

TEST(AnswerQuery, LayersFollowThePipelineInOrder) {
  const ModelCatalog catalog = syntheticCatalog();
  const Scene s = sceneWithChairAndFailure();
  AnswerOptions options;
  options.keepLayers = true;
  options.diagnose = false;
  const QueryAnswer a = answerQuery(s, catalog, {"cup"}, sceneGridGeometry(s), options);
  const std::vector<std::string> n = names(a.layers);
  ASSERT_GE(n.size(), 7u);
  EXPECT_EQ(n.back().substr(3), "combined");
  EXPECT_EQ(n[n.size() - 2].substr(3), "repeller");
  EXPECT_EQ(n[n.size() - 3].substr(3), "unoccupied");
  EXPECT_EQ(n[n.size() - 4].substr(3), "merged");
  for (std::size_t i = 0; i < n.size(); ++i) EXPECT_EQ(std::stoi(n[i].substr(0, 2)), static_cast<int>(i + 1)) << n[i];
  bool armRight = false, type = false, edge = false;
  for (const std::string& name : n) {
    armRight |= name.substr(3) == "arm_right";
    type |= name.substr(3) == "type_cup";
    edge |= name.find("_edge") != std::string::npos;
  }
  EXPECT_TRUE(armRight && type && edge);
  EXPECT_EQ(maxAbsDifference(a.layers.back().grid, a.probability), 0.0);
  for (float v : a.layers[n.size() - 3].grid.data()) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
}

TEST(AnswerQuery, TwoObjectLayersAndParts) {
  const ModelCatalog catalog = syntheticCatalog();
  Scene s = kitchen(Pose2{3.0, 2.0, 0.0}, 0.075, -0.2, kPi / 2 - 2.0 * kPi / 3.0);
  s.objects[0].name = "a";
  SceneObject b = s.objects[0];
  b.name = "b";
  b.position = Vector2(2.925, 1.8);
  b.yaw = kPi / 2 + 2.0 * kPi / 3.0;
  s.objects.push_back(b);
  AnswerOptions options;
  options.keepLayers = true;
  const QueryAnswer a = answerQuery(s, catalog, {"a", "b"}, sceneGridGeometry(s), options);
  const std::vector<std::string> n = names(a.layers);
  bool rl = false, lr = false, prefixed = false;
  for (const std::string& name : n) {
    rl |= name.substr(3) == "two_objects_RL";
    lr |= name.substr(3) == "two_objects_LR";
    prefixed |= name.substr(3) == "b_merged";
  }
  EXPECT_TRUE(rl && lr && prefixed);
  EXPECT_EQ(a.report.object, "a,b");
  ASSERT_EQ(a.report.objects.size(), 2u);
  EXPECT_EQ(a.report.scheme, "RL");
  EXPECT_EQ(a.report.diagnosis, "ok");
  EXPECT_EQ(a.report.parts[0].object, "a");
  EXPECT_GT(a.report.best.p, 0.5);
}

}  // namespace
}  // namespace arplace
