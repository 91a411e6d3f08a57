#include "arplace/place/catalog.hpp"

#include <gtest/gtest.h>

namespace arplace {
namespace {

GeneralizedSuccessModel namedModel(const std::string& grasp, Arm arm, const std::string& robot) {
  GeneralizedSuccessModel m;
  m.grasp = grasp;
  m.arm = arm;
  m.robot = robot;
  return m;
}

ModelCatalog exampleCatalog() {
  ModelCatalog c;
  c.typeGrasps = {{"cup", {"side"}}, {"glass", {"top"}}, {"bowl", {"side", "top"}}};
  c.models["side"].emplace(Arm::Right, namedModel("side", Arm::Right, "side-right"));
  c.models["side"].emplace(Arm::Left, namedModel("side", Arm::Left, "side-left"));
  c.models["top"].emplace(Arm::Right, namedModel("top", Arm::Right, "top-right"));
  return c;
}

TEST(ModelCatalog, FindsTheModelOfGraspAndArm) {
  const ModelCatalog c = exampleCatalog();
  ASSERT_NE(c.find("side", Arm::Right), nullptr);
  EXPECT_EQ(c.find("side", Arm::Right)->robot, "side-right");
  EXPECT_EQ(c.find("side", Arm::Left)->robot, "side-left");
  EXPECT_EQ(c.find("top", Arm::Right)->robot, "top-right");
  EXPECT_EQ(c.find("side", Arm::Right), &c.models.at("side").at(Arm::Right));
}

TEST(ModelCatalog, MissingModelsAreNull) {
  const ModelCatalog c = exampleCatalog();
  EXPECT_EQ(c.find("top", Arm::Left), nullptr);  // mirror the right one (dissertation 5.4)
  EXPECT_EQ(c.find("pinch", Arm::Right), nullptr);
  EXPECT_EQ(ModelCatalog{}.find("side", Arm::Right), nullptr);
}

TEST(ModelCatalog, GraspsOfAType) {
  const ModelCatalog c = exampleCatalog();
  EXPECT_EQ(c.graspsOf("cup"), (std::vector<std::string>{"side"}));
  EXPECT_EQ(c.graspsOf("bowl"), (std::vector<std::string>{"side", "top"}));
  EXPECT_TRUE(c.graspsOf("plate").empty());
  EXPECT_TRUE(ModelCatalog{}.graspsOf("cup").empty());
  EXPECT_EQ(&c.graspsOf("cup"), &c.typeGrasps.at("cup"));  // a reference into the catalog, no copy
  EXPECT_DOUBLE_EQ(ModelCatalog{}.robotRadius, 0.25);
}

}  // namespace
}  // namespace arplace
