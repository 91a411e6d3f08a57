// Evaluation configs: the shipped ones parse, and bad ones give one clear error naming the file,
// the field and the value.
#include "arplace/base/error.hpp"
#include "arplace/eval/config.hpp"
#include "support/run_cli.hpp"
#include "support/text.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace arplace {
namespace {

const std::filesystem::path kEvaluationDir = test::sourceDir() / "evaluation";

const std::string kGood = R"(version: 1
seed: 5
robot: ../robots/b21r.yaml
models: ../models
capability_map: ../maps/b21r_right.capmap
object: cup
arm: right
runner: analytic
placement:
  trials: 4
  object: {dx: [0.1, 0.3], dpsi: -1.5708}
  sweeps:
    object: {sigma_obj: [0.0, 0.1], sigma_rob: 0.05}
    both: {sigma: 0.2}
)";

EvaluationConfig parse(const std::string& yaml) { return parseEvaluationConfig(yaml, "eval.yaml", kEvaluationDir); }

// The message of the InvalidInput that parsing `yaml` throws ("" when it does not throw).
std::string errorOf(const std::string& yaml) {
  try {
    parse(yaml);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(EvaluationConfig, ParsesAGoodConfig) {
  const EvaluationConfig c = parse(kGood);
  EXPECT_EQ(c.source, "eval.yaml");
  EXPECT_EQ(c.robot, kEvaluationDir / "../robots/b21r.yaml");
  EXPECT_EQ(c.models, kEvaluationDir / "../models");
  ASSERT_TRUE(c.capabilityMap.has_value());
  EXPECT_EQ(c.runner, RunnerKind::Analytic);
  EXPECT_FALSE(c.graspGiven);
  ASSERT_TRUE(c.placement.has_value());
  const PlacementConfig& p = *c.placement;
  EXPECT_EQ(p.seed, 5u);
  EXPECT_EQ(p.trials, 4);
  EXPECT_EQ(p.object, "cup");
  EXPECT_EQ(p.arm, Arm::Right);
  EXPECT_DOUBLE_EQ(p.objectDx.min, 0.1);
  EXPECT_DOUBLE_EQ(p.objectDx.max, 0.3);
  EXPECT_DOUBLE_EQ(p.objectDpsi.min, -1.5708);
  EXPECT_DOUBLE_EQ(p.objectDpsi.max, -1.5708);
  ASSERT_EQ(p.levels.size(), 3u);
  EXPECT_EQ(p.levels[0].sweep, SweepKind::Object);
  EXPECT_DOUBLE_EQ(p.levels[1].sigmaObj, 0.1);
  EXPECT_DOUBLE_EQ(p.levels[1].sigmaRob, 0.05);
  EXPECT_EQ(p.levels[2].sweep, SweepKind::Both);
  EXPECT_DOUBLE_EQ(p.levels[2].sigmaObj, 0.2);
  EXPECT_DOUBLE_EQ(p.levels[2].sigmaRob, 0.2);
  EXPECT_EQ(p.strategies.size(), 4u);  // all four by default
  EXPECT_DOUBLE_EQ(p.fixed.sumDx, 0.68);
  EXPECT_DOUBLE_EQ(p.fixed.dy, -0.09);
}

TEST(EvaluationConfig, TheShippedConfigsParseAndPrepare) {
  for (const char* name : {"smoke.yaml", "placement.yaml"}) {
    const EvaluationConfig c = loadEvaluationConfig(kEvaluationDir / name);
    ASSERT_TRUE(c.placement.has_value()) << name;
    EXPECT_EQ(c.runner, RunnerKind::Mujoco) << name;
    const EvaluationSetup s = prepareEvaluation(c);
    EXPECT_EQ(s.config.placement->grasp, "side");
    EXPECT_DOUBLE_EQ(s.config.placement->robotRadius, 0.25);
    EXPECT_NE(s.resources().model, nullptr);
    EXPECT_NE(s.resources().map, nullptr);
    EXPECT_TRUE(static_cast<bool>(s.runnerFactory));
    EXPECT_TRUE(validatePlacementConfig(*s.config.placement).empty()) << name;
  }
  const EvaluationConfig full = loadEvaluationConfig(kEvaluationDir / "placement.yaml");
  EXPECT_EQ(full.placement->levels.size(), 18u);  // three sweeps of six levels (Fig. 4.30)
  EXPECT_GE(full.placement->trials, 100);
}

TEST(EvaluationConfig, ErrorsNameTheFileTheFieldAndTheValue) {
  struct Case {
    std::string from, to, expected;
  };
  const Case cases[] = {
      {"trials: 4", "trials: 0", "eval.yaml: placement.trials: must be an integer in [1, 1000000], got '0'"},
      {"trials: 4", "trials: 4\n  colour: red", "eval.yaml: placement.colour: unknown field"},
      {"arm: right", "arm: middle", "eval.yaml: arm: expected right or left, got 'middle'"},
      {"sigma_rob: 0.05", "sigma_rob: -0.05", "eval.yaml: placement.sweeps.object.sigma_rob: must be >= 0, got '-0.05'"},
      {"[0.0, 0.1]", "[0.0, .nan]", "eval.yaml: placement.sweeps.object.sigma_obj[1]: not a finite number: '.nan'"},
      {"dx: [0.1, 0.3]", "dx: [0.3, 0.1]", "eval.yaml: placement.object.dx: min 0.3 must be <= max 0.1"},
      {"dx: [0.1, 0.3]", "dx: [0.1, 0.3, 0.5]", "eval.yaml: placement.object.dx: expected [min, max]"},
      {"runner: analytic", "runner: gazebo", "eval.yaml: runner: unknown runner 'gazebo'"},
      {"seed: 5", "seed: -5", "eval.yaml: seed: expected a non-negative 64-bit integer, got '-5'"},
      {"version: 1", "version: 2", "eval.yaml: version: unsupported version '2'"},
      {"  sweeps:", "  strategies: [ARPLACE, SMART]\n  sweeps:", "eval.yaml: placement.strategies[1]: unknown strategy 'SMART'"},
      {"  sweeps:", "  strategies: [FIXED, FIXED]\n  sweeps:", "eval.yaml: placement.strategies[1]: strategy FIXED listed twice"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(test::replacedOnce(kGood, c.from, c.to));
    EXPECT_NE(message.find(c.expected), std::string::npos) << "got: " << message;
  }
  EXPECT_NE(errorOf(test::replacedOnce(kGood, "seed: 5\n", "")).find("eval.yaml: seed: missing field"), std::string::npos);
  const std::string noSweeps = test::replacedOnce(test::replacedOnce(kGood, "    object: {sigma_obj: [0.0, 0.1], sigma_rob: 0.05}\n", ""),
                                        "    both: {sigma: 0.2}\n", "");
  EXPECT_NE(errorOf(noSweeps).find("placement.sweeps"), std::string::npos) << errorOf(noSweeps);
  EXPECT_NE(errorOf(kGood + "two_objects: {}\n").find("eval.yaml: two_objects.scene: missing field"), std::string::npos)
      << errorOf(kGood + "two_objects: {}\n");
  EXPECT_NE(errorOf("[1, 2").find("eval.yaml: not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf("").find("eval.yaml: empty document (expected an evaluation config map)"), std::string::npos);
  EXPECT_THROW(loadEvaluationConfig(kEvaluationDir / "does_not_exist.yaml"), InvalidInput);
}

const std::string kUtility = R"(version: 1
seed: 9
robot: ../robots/b21r.yaml
models: ../models
runner: analytic
utility:
  scene: ../scenes/kitchen.scene.yaml
  object: cup1
  objects: {from: [2.92, 1.9], to: [3.32, 1.9], yaw: -1.5708, count: 3}
  robots: {from: [1.82, 2.9], to: [4.42, 2.9], count: 2}
  tasks: {A: 30, B: 330}
  w_time: 0.5
  execute: {stride: 2, repetitions: 1, time_sigma: 0.1}
)";

TEST(EvaluationConfig, ParsesAUtilityStudyWithoutPlacementFields) {
  const EvaluationConfig c = parse(kUtility);
  EXPECT_FALSE(c.placement.has_value());
  ASSERT_TRUE(c.utility.has_value());
  const UtilityStudyConfig& u = *c.utility;
  EXPECT_EQ(c.utilityScene, kEvaluationDir / "../scenes/kitchen.scene.yaml");
  EXPECT_EQ(u.seed, 9u);
  EXPECT_EQ(u.object, "cup1");
  EXPECT_EQ(u.objects.count, 3);
  EXPECT_DOUBLE_EQ(u.objects.x1, 3.32);
  EXPECT_DOUBLE_EQ(u.objects.yaw, -1.5708);
  EXPECT_DOUBLE_EQ(u.robots.y0, 2.9);
  ASSERT_EQ(u.tasks.size(), 2u);
  EXPECT_EQ(u.tasks[1].name, "B");
  EXPECT_DOUBLE_EQ(u.tasks[1].wSuccess, 330.0);
  EXPECT_DOUBLE_EQ(u.wTime, 0.5);
  EXPECT_EQ(u.executeStride, 2);
  EXPECT_EQ(u.repetitions, 1);
  EXPECT_DOUBLE_EQ(u.timeSigma, 0.1);
  const EvaluationSetup s = prepareEvaluation(c);
  ASSERT_TRUE(s.utilityScene.has_value());
  EXPECT_DOUBLE_EQ(s.config.utility->robotRadius, s.catalog.robotRadius);

  const EvaluationConfig shipped = loadEvaluationConfig(kEvaluationDir / "utility.yaml");
  ASSERT_TRUE(shipped.utility.has_value());
  EXPECT_EQ(shipped.utility->objects.count, 21);  // 6.3.6: 21 x 21 x 3
  EXPECT_EQ(shipped.utility->robots.count, 21);
  EXPECT_EQ(shipped.utility->tasks.size(), 3u);
  EXPECT_EQ(shipped.utility->repetitions, 6);
  EXPECT_NO_THROW(prepareEvaluation(shipped));

  const std::string message = errorOf(test::replacedOnce(kUtility, "tasks: {A: 30, B: 330}", "tasks: {A: 30, overall: 5}"));
  EXPECT_NE(message.find("eval.yaml: utility.tasks.overall: 'overall' is reserved"), std::string::npos) << message;
  EXPECT_NE(errorOf(test::replacedOnce(kUtility, "count: 3", "count: 0")).find("eval.yaml: utility.objects.count: must be an integer in [1, 1000]"),
            std::string::npos);
  EXPECT_NE(errorOf(test::replacedOnce(kUtility, "  scene: ../scenes/kitchen.scene.yaml\n", "")).find("eval.yaml: utility.scene: missing field"),
            std::string::npos);
  EXPECT_NE(errorOf(test::replacedOnce(kUtility, "from: [1.82, 2.9]", "from: [1.82]")).find("eval.yaml: utility.robots.from: expected [x, y]"),
            std::string::npos);
  try {
    prepareEvaluation(parse(test::replacedOnce(kUtility, "object: cup1", "object: mug")));
    ADD_FAILURE() << "expected an error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("eval.yaml: utility.object: no object 'mug'"), std::string::npos) << e.what();
  }
}

TEST(EvaluationConfig, PrepareChecksThatThePiecesFit) {
  auto prepareError = [](const std::string& yaml) -> std::string {
    try {
      prepareEvaluation(parse(yaml));
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(prepareError(kGood), "");
  EXPECT_NE(prepareError(test::replacedOnce(kGood, "object: cup", "object: teapot")).find("eval.yaml: object: type 'teapot' unknown"),
            std::string::npos);
  EXPECT_NE(prepareError(test::replacedOnce(kGood, "arm: right", "grasp: top\narm: right")).find("eval.yaml: grasp: 'top' is not a grasp"),
            std::string::npos);
  EXPECT_NE(prepareError(test::replacedOnce(kGood, "capability_map: ../maps/b21r_right.capmap\n", ""))
                .find("eval.yaml: capability_map: missing field"),
            std::string::npos);
  EXPECT_NE(prepareError(test::replacedOnce(kGood, "b21r_right.capmap", "b21r_left.capmap")).find("eval.yaml: capability_map: the map"),
            std::string::npos);
  // Without the capability-map strategies no map is needed.
  EXPECT_EQ(prepareError(test::replacedOnce(test::replacedOnce(kGood, "capability_map: ../maps/b21r_right.capmap\n", ""), "  sweeps:",
                                  "  strategies: [ARPLACE, FIXED]\n  sweeps:")),
            "");
  const std::string nearTable = test::replacedOnce(kGood, "  sweeps:", "  candidates: {dx_min: -0.1}\n  sweeps:");
  EXPECT_NE(prepareError(nearTable).find("eval.yaml: placement.candidates.dx_min: must be <= -(robot radius"), std::string::npos)
      << prepareError(nearTable);
  EXPECT_NE(prepareError(test::replacedOnce(kGood, "../models", "../no_models")).find("no_models"), std::string::npos);
}

const std::string kTwoObjects = R"(version: 1
seed: 11
robot: ../robots/b21r.yaml
models: ../models
runner: analytic
two_objects:
  scene: ../scenes/kitchen.scene.yaml
  type: cup
  first: [3.3, 1.55, 1.5708]
  second_yaw: -1.5708
  direction: [0, 2]
  distances: [0.2, 0.4]
  sigma_position: 0.02
  sigma_yaw: 0.1
  task: {w_success: 40, w_time: 0.2, manipulation_s: 10, two_object_threshold: 0.8}
  repetitions: 3
  time_sigma: 0.1
)";

TEST(EvaluationConfig, ParsesATwoObjectStudy) {
  const EvaluationConfig c = parse(kTwoObjects);
  EXPECT_FALSE(c.placement.has_value());
  EXPECT_FALSE(c.utility.has_value());
  ASSERT_TRUE(c.twoObjects.has_value());
  const TwoObjectsConfig& t = *c.twoObjects;
  EXPECT_EQ(c.twoObjectsScene, kEvaluationDir / "../scenes/kitchen.scene.yaml");
  EXPECT_EQ(t.seed, 11u);
  EXPECT_EQ(t.type, "cup");
  EXPECT_DOUBLE_EQ(t.first.x, 3.3);
  EXPECT_DOUBLE_EQ(t.first.yaw, 1.5708);
  EXPECT_DOUBLE_EQ(t.secondYaw, -1.5708);
  EXPECT_DOUBLE_EQ(t.direction.y(), 1.0);  // normalised
  ASSERT_EQ(t.distances.size(), 2u);
  EXPECT_DOUBLE_EQ(t.distances[1], 0.4);
  EXPECT_DOUBLE_EQ(t.sigmaPosition, 0.02);
  EXPECT_DOUBLE_EQ(t.sigmaYaw, 0.1);
  EXPECT_DOUBLE_EQ(t.wSuccess, 40.0);
  EXPECT_DOUBLE_EQ(t.wTime, 0.2);
  EXPECT_DOUBLE_EQ(t.manipulationS, 10.0);
  EXPECT_DOUBLE_EQ(t.threshold, 0.8);
  EXPECT_EQ(t.repetitions, 3);
  EXPECT_DOUBLE_EQ(t.timeSigma, 0.1);
  const EvaluationSetup s = prepareEvaluation(c);
  ASSERT_TRUE(s.twoObjectsScene.has_value());

  const EvaluationConfig shipped = loadEvaluationConfig(kEvaluationDir / "two_objects.yaml");
  ASSERT_TRUE(shipped.twoObjects.has_value());
  EXPECT_EQ(shipped.twoObjects->distances.size(), 9u);  // 5.6.3.3: 20-60 cm in 5 cm steps
  EXPECT_DOUBLE_EQ(shipped.twoObjects->distances.front(), 0.20);
  EXPECT_DOUBLE_EQ(shipped.twoObjects->distances.back(), 0.60);
  EXPECT_DOUBLE_EQ(shipped.twoObjects->threshold, 0.85);
  EXPECT_NO_THROW(prepareEvaluation(shipped));

  struct Case {
    std::string from, to, expected;
  };
  const Case cases[] = {
      {"distances: [0.2, 0.4]", "distances: [0.2, -0.4]", "eval.yaml: two_objects.distances[1]: must be > 0"},
      {"distances: [0.2, 0.4]", "distances: []", "eval.yaml: two_objects.distances: give 1 to 100 distances"},
      {"direction: [0, 2]", "direction: [0, 0]", "eval.yaml: two_objects.direction: must not be the zero vector"},
      {"first: [3.3, 1.55, 1.5708]", "first: [3.3, 1.55]", "eval.yaml: two_objects.first: expected [x, y, yaw]"},
      {"two_object_threshold: 0.8", "two_object_threshold: 1.5", "eval.yaml: two_objects.task.two_object_threshold: must be in [0, 1]"},
      {"repetitions: 3", "repetitions: 0", "eval.yaml: two_objects.repetitions: must be an integer in [1, 100000]"},
      {"time_sigma: 0.1", "time_sigma: 3", "eval.yaml: two_objects.time_sigma: must be at most 2"},
      {"  type: cup\n", "  type: cup\n  colour: red\n", "eval.yaml: two_objects.colour: unknown field"},
      {"sigma_yaw: 0.1", "sigma_yaw: -0.1", "eval.yaml: two_objects.sigma_yaw: must be >= 0"},
  };
  for (const Case& k : cases) {
    const std::string message = errorOf(test::replacedOnce(kTwoObjects, k.from, k.to));
    EXPECT_NE(message.find(k.expected), std::string::npos) << "got: " << message;
  }
  auto prepareError = [](const std::string& yaml) -> std::string {
    try {
      prepareEvaluation(parse(yaml));
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(prepareError(test::replacedOnce(kTwoObjects, "type: cup", "type: teapot")).find("eval.yaml: two_objects.type: type 'teapot' unknown"),
            std::string::npos);
}

}  // namespace
}  // namespace arplace
