#include "arplace/io/scene_yaml.hpp"

#include "arplace/base/error.hpp"
#include "arplace/geometry/detection.hpp"
#include "arplace/geometry/table.hpp"
#include "arplace/pipeline/report.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace arplace::io {
namespace {

// A valid scene that uses every field of the format once (docs/design.md §4).
const std::string kValid = R"(version: 1
grid: {resolution: 0.05, bounds: [0.0, -0.5, 6.0, 5.0]}
samples: {object: 100, seed: 7}
robot:
  pose: [4.5, 3.9, -1.5708]
  covariance: [[0.0016, 0], [0, 0.0016]]
tables:
  - name: kitchen_table
    pose: [3.1, 1.7, 1.5708]
    size: [1.2, 0.8]
    height: 0.727
    covariance: [[0.0004, 0], [0, 0.0004]]
  - name: round_table
    pose: [1.0, 4.0, 0.0]
    round: {radius: 0.5, sides: 11}
  - name: poly_table
    pose: [5.0, 0.5, 0.0]
    polygon: [[-0.3, -0.3], [0.3, -0.3], [0.0, 0.3]]
obstacles:
  - {name: chair, pose: [2.3, 1.1, 0.0], size: [0.45, 0.45], covariance: [[0.0016, 0], [0, 0.0016]]}
objects:
  - name: cup1
    on: kitchen_table
    pose: [2.9, 1.95, -1.5708]
    covariance: [[0.0009, 0, 0], [0, 0.0009, 0], [0, 0, 0.04]]
    types: {cup: 1.0}
  - name: obj2
    on: round_table
    pose: [1.1, 4.0, null]
    covariance: [[0.0144, 0], [0, 0.0144]]
    types: {cup: 0.45, glass: 0.55}
failures: [[2.30, 1.50]]
task:
  arms: [right, left]
  w_success: 30
  w_time: 0.1
  w_energy: 0.0
models: ../models
put_down: [5.0, 0.8, -1.5708]
)";

// Replaces the single occurrence of `from` in `text`; fails the test when it is not exactly one.
std::string mutate(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "mutation source not found: " << from;
  if (pos == std::string::npos) return text;
  EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "mutation source not unique: " << from;
  std::string out = text;
  out.replace(pos, from.size(), to);
  return out;
}

std::string sceneErrorOf(const std::string& text) {
  try {
    parseScene(text, "scene.yaml");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "<no error>";
}

// Parses or throws InvalidInput, nothing else (no crash, no other exception type).
void expectSceneParsesOrInvalidInput(const std::string& text) {
  try {
    (void)parseScene(text, "fuzz.yaml");
  } catch (const InvalidInput&) {
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected exception " << typeid(e).name() << ": " << e.what() << "\ninput:\n" << text;
  }
}

void expectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.grid.resolution, b.grid.resolution);
  EXPECT_EQ(a.grid.bounds, b.grid.bounds);
  EXPECT_EQ(a.samples.objectSamples, b.samples.objectSamples);
  EXPECT_EQ(a.samples.seed, b.samples.seed);
  EXPECT_EQ(a.robot.pose.x, b.robot.pose.x);
  EXPECT_EQ(a.robot.pose.y, b.robot.pose.y);
  EXPECT_EQ(a.robot.pose.yaw, b.robot.pose.yaw);
  EXPECT_TRUE(a.robot.covariance == b.robot.covariance) << a.robot.covariance << "\nvs\n" << b.robot.covariance;
  ASSERT_EQ(a.robot.particles.size(), b.robot.particles.size());
  for (std::size_t i = 0; i < a.robot.particles.size(); ++i) {
    EXPECT_TRUE(a.robot.particles[i].position == b.robot.particles[i].position);
    EXPECT_EQ(a.robot.particles[i].weight, b.robot.particles[i].weight);
  }
  ASSERT_EQ(a.tables.size(), b.tables.size());
  for (std::size_t i = 0; i < a.tables.size(); ++i) {
    const Table& s = a.tables[i];
    const Table& t = b.tables[i];
    EXPECT_EQ(s.name, t.name);
    EXPECT_EQ(s.pose.x, t.pose.x);
    EXPECT_EQ(s.pose.y, t.pose.y);
    EXPECT_EQ(s.pose.yaw, t.pose.yaw);
    EXPECT_TRUE(s.outline == t.outline) << "table " << i;
    EXPECT_EQ(s.height, t.height);
    ASSERT_EQ(s.covariance.has_value(), t.covariance.has_value());
    if (s.covariance) {
      EXPECT_TRUE(*s.covariance == *t.covariance);
    }
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    const Obstacle& s = a.obstacles[i];
    const Obstacle& t = b.obstacles[i];
    EXPECT_EQ(s.name, t.name);
    EXPECT_EQ(s.pose.x, t.pose.x);
    EXPECT_EQ(s.pose.y, t.pose.y);
    EXPECT_EQ(s.pose.yaw, t.pose.yaw);
    EXPECT_EQ(s.length, t.length);
    EXPECT_EQ(s.width, t.width);
    ASSERT_EQ(s.covariance.has_value(), t.covariance.has_value());
    if (s.covariance) {
      EXPECT_TRUE(*s.covariance == *t.covariance);
    }
  }
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    const SceneObject& s = a.objects[i];
    const SceneObject& t = b.objects[i];
    EXPECT_EQ(s.name, t.name);
    EXPECT_EQ(s.table, t.table);
    EXPECT_TRUE(s.position == t.position);
    EXPECT_EQ(s.yaw, t.yaw);
    EXPECT_TRUE(s.covariance == t.covariance) << s.covariance << "\nvs\n" << t.covariance;
    EXPECT_EQ(s.types, t.types);
  }
  EXPECT_EQ(a.failures, b.failures);
  EXPECT_EQ(a.task.arms, b.task.arms);
  EXPECT_EQ(a.task.wSuccess, b.task.wSuccess);
  EXPECT_EQ(a.task.wTime, b.task.wTime);
  EXPECT_EQ(a.task.wEnergy, b.task.wEnergy);
  EXPECT_EQ(a.task.manipulationSeconds, b.task.manipulationSeconds);
  EXPECT_EQ(a.task.twoObjectThreshold, b.task.twoObjectThreshold);
  EXPECT_EQ(a.models, b.models);
  ASSERT_EQ(a.putDown.has_value(), b.putDown.has_value());
  if (a.putDown) {
    EXPECT_EQ(a.putDown->x, b.putDown->x);
    EXPECT_EQ(a.putDown->y, b.putDown->y);
    EXPECT_EQ(a.putDown->yaw, b.putDown->yaw);
  }
}

TEST(SceneYaml, ParsesEveryField) {
  const Scene s = parseScene(kValid, "scene.yaml");
  EXPECT_EQ(s.version, 1);
  EXPECT_DOUBLE_EQ(s.grid.resolution, 0.05);
  ASSERT_TRUE(s.grid.bounds.has_value());
  EXPECT_EQ(*s.grid.bounds, (std::array<double, 4>{0.0, -0.5, 6.0, 5.0}));
  EXPECT_EQ(s.samples.objectSamples, 100);
  EXPECT_EQ(s.samples.seed, 7u);

  EXPECT_DOUBLE_EQ(s.robot.pose.x, 4.5);
  EXPECT_DOUBLE_EQ(s.robot.pose.y, 3.9);
  EXPECT_DOUBLE_EQ(s.robot.pose.yaw, -1.5708);
  Matrix3 robotCov = Matrix3::Zero();
  robotCov(0, 0) = robotCov(1, 1) = 0.0016;  // a 2x2 covariance leaves the yaw entries 0
  EXPECT_TRUE(s.robot.covariance == robotCov);
  EXPECT_TRUE(s.robot.particles.empty());

  ASSERT_EQ(s.tables.size(), 3u);
  const Table rect = Table::rectangle("kitchen_table", {3.1, 1.7, 1.5708}, 1.2, 0.8);
  EXPECT_EQ(s.tables[0].name, "kitchen_table");
  EXPECT_TRUE(s.tables[0].outline == rect.outline);
  EXPECT_DOUBLE_EQ(s.tables[0].height, 0.727);
  ASSERT_TRUE(s.tables[0].covariance.has_value());
  EXPECT_DOUBLE_EQ((*s.tables[0].covariance)(1, 1), 0.0004);
  EXPECT_TRUE(s.tables[1].outline == Table::round("round_table", {1.0, 4.0, 0.0}, 0.5, 11).outline);
  EXPECT_EQ(s.tables[1].edgeCount(), 11);
  EXPECT_DOUBLE_EQ(s.tables[1].height, 0.727);  // default
  EXPECT_FALSE(s.tables[1].covariance.has_value());
  ASSERT_EQ(s.tables[2].outline.size(), 3u);
  EXPECT_TRUE(s.tables[2].outline[2] == Vector2(0.0, 0.3));

  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].name, "chair");
  EXPECT_DOUBLE_EQ(s.obstacles[0].length, 0.45);
  EXPECT_DOUBLE_EQ(s.obstacles[0].width, 0.45);
  ASSERT_TRUE(s.obstacles[0].covariance.has_value());

  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "cup1");
  EXPECT_EQ(s.objects[0].table, "kitchen_table");
  ASSERT_TRUE(s.objects[0].yaw.has_value());
  EXPECT_DOUBLE_EQ(*s.objects[0].yaw, -1.5708);
  EXPECT_DOUBLE_EQ(s.objects[0].covariance(2, 2), 0.04);
  EXPECT_FALSE(s.objects[1].yaw.has_value());
  EXPECT_DOUBLE_EQ(s.objects[1].covariance(0, 0), 0.0144);
  EXPECT_EQ(s.objects[1].covariance(2, 2), 0.0);  // 2x2: zero yaw variance
  const std::vector<std::pair<std::string, double>> types{{"cup", 0.45}, {"glass", 0.55}};
  EXPECT_EQ(s.objects[1].types, types);  // file order kept

  ASSERT_EQ(s.failures.size(), 1u);
  EXPECT_TRUE(s.failures[0] == Vector2(2.30, 1.50));
  EXPECT_EQ(s.task.arms, (std::vector<Arm>{Arm::Right, Arm::Left}));
  EXPECT_DOUBLE_EQ(s.task.wSuccess, 30.0);
  EXPECT_DOUBLE_EQ(s.task.wTime, 0.1);
  EXPECT_DOUBLE_EQ(s.task.wEnergy, 0.0);
  EXPECT_EQ(s.models, "../models");
  ASSERT_TRUE(s.putDown.has_value());
  EXPECT_DOUBLE_EQ(s.putDown->x, 5.0);
}

TEST(SceneYaml, DefaultsOfOptionalFields) {
  const Scene s = parseScene("version: 1\nrobot: {pose: [0, 0, 0]}\n", "min.yaml");
  EXPECT_EQ(s.grid.resolution, 0.05);
  EXPECT_FALSE(s.grid.bounds.has_value());
  EXPECT_EQ(s.samples.objectSamples, 100);
  EXPECT_EQ(s.samples.seed, 1u);
  EXPECT_TRUE(s.robot.covariance.isZero(0.0));
  EXPECT_TRUE(s.tables.empty());
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_TRUE(s.objects.empty());
  EXPECT_TRUE(s.failures.empty());
  EXPECT_EQ(s.task.arms, (std::vector<Arm>{Arm::Right, Arm::Left}));
  EXPECT_EQ(s.task.wSuccess, 30.0);
  EXPECT_EQ(s.task.wTime, 0.0);
  EXPECT_EQ(s.task.wEnergy, 0.0);
  EXPECT_EQ(s.models, "../models");
  EXPECT_FALSE(s.putDown.has_value());
}

TEST(SceneYaml, OptionalFieldsMayBeNull) {
  const Scene s = parseScene("version: 1\nrobot: {pose: [0, 0, 0], covariance: ~}\ngrid:\nput_down: null\n", "n.yaml");
  EXPECT_FALSE(s.putDown.has_value());
  EXPECT_EQ(s.grid.resolution, 0.05);
}

TEST(SceneYaml, ObjectCovarianceWithoutObjectShapes) {
  // An object without a covariance is known exactly; a table height defaults to 0.727 m.
  const std::string text = mutate(kValid, "    covariance: [[0.0009, 0, 0], [0, 0.0009, 0], [0, 0, 0.04]]\n", "");
  const Scene s = parseScene(text, "scene.yaml");
  EXPECT_TRUE(s.objects[0].covariance.isZero(0.0));
}

TEST(SceneYaml, UnknownYawSpellings) {
  for (const char* spelling : {"null", "~", "Null", "NULL"}) {
    const Scene s = parseScene(mutate(kValid, "[1.1, 4.0, null]", std::string("[1.1, 4.0, ") + spelling + "]"), "s");
    EXPECT_FALSE(s.objects[1].yaw.has_value()) << spelling;
  }
  // A quoted "null" is a string, not a number.
  EXPECT_NE(sceneErrorOf(mutate(kValid, "[1.1, 4.0, null]", "[1.1, 4.0, \"null\"]")).find("objects[1].pose[2]: expected a number"),
            std::string::npos);
}

TEST(SceneYaml, AnglesAreNormalised) {
  const Scene s = parseScene(mutate(kValid, "pose: [4.5, 3.9, -1.5708]", "pose: [4.5, 3.9, 4.0]"), "s");
  EXPECT_NEAR(s.robot.pose.yaw, 4.0 - 2.0 * kPi, 1e-15);
  const Scene t = parseScene(mutate(kValid, "pose: [2.9, 1.95, -1.5708]", "pose: [2.9, 1.95, 7.0]"), "s");
  EXPECT_NEAR(*t.objects[0].yaw, 7.0 - 2.0 * kPi, 1e-15);
}

TEST(SceneYaml, NumberSpellings) {
  const Scene s = parseScene(mutate(kValid, "w_success: 30", "w_success: +3e1"), "s");
  EXPECT_EQ(s.task.wSuccess, 30.0);
  const Scene t = parseScene(mutate(kValid, "seed: 7", "seed: 18446744073709551615"), "s");
  EXPECT_EQ(t.samples.seed, 18446744073709551615ull);
  const Scene u = parseScene(mutate(kValid, "object: 100", "object: 1e3"), "s");
  EXPECT_EQ(u.samples.objectSamples, 1000);
}

TEST(SceneYaml, ParticlesInsteadOfCovariance) {
  const std::string text = mutate(kValid, "  covariance: [[0.0016, 0], [0, 0.0016]]\n",
                                  "  particles: [[4.5, 3.9, 0.7], [4.6, 1.0, 0.3], [4.4, 3.8, 0]]\n");
  const Scene s = parseScene(text, "s");
  ASSERT_EQ(s.robot.particles.size(), 3u);
  EXPECT_TRUE(s.robot.particles[1].position == Vector2(4.6, 1.0));
  EXPECT_EQ(s.robot.particles[1].weight, 0.3);
  EXPECT_EQ(s.robot.particles[2].weight, 0.0);
  EXPECT_TRUE(s.robot.covariance.isZero(0.0));
}

TEST(SceneYaml, ThreeByThreeRobotCovariance) {
  const Scene s = parseScene(mutate(kValid, "  covariance: [[0.0016, 0], [0, 0.0016]]\n",
                                    "  covariance: [[0.0016, 0.0001, 0], [0.0001, 0.0016, 0], [0, 0, 0.01]]\n"),
                             "s");
  EXPECT_EQ(s.robot.covariance(0, 1), 0.0001);
  EXPECT_EQ(s.robot.covariance(2, 2), 0.01);
}

struct Mutation {
  std::string from;
  std::string to;
  std::string field;    // exact dotted path in the message ("" for whole-file errors)
  std::string problem;  // substring of the problem
};

void PrintTo(const Mutation& m, std::ostream* os) { *os << "'" << m.from << "' -> '" << m.to << "'"; }

class SceneFieldErrors : public testing::TestWithParam<Mutation> {};

TEST_P(SceneFieldErrors, NamesFieldAndProblem) {
  const Mutation& m = GetParam();
  const std::string text = mutate(kValid, m.from, m.to);
  const std::string msg = sceneErrorOf(text);
  const std::string prefix = m.field.empty() ? "scene.yaml: " : "scene.yaml: " + m.field + ": ";
  EXPECT_EQ(msg.rfind(prefix, 0), 0u) << "message: " << msg << "\nexpected prefix: " << prefix;
  EXPECT_NE(msg.find(m.problem), std::string::npos) << "message: " << msg << "\nexpected problem: " << m.problem;
}

const std::string kRobotCov = "  covariance: [[0.0016, 0], [0, 0.0016]]";
const std::string kCupCov = "[[0.0009, 0, 0], [0, 0.0009, 0], [0, 0, 0.04]]";

INSTANTIATE_TEST_SUITE_P(
    EveryField, SceneFieldErrors,
    testing::Values(
        // version
        Mutation{"version: 1", "version: 2", "version", "unsupported version '2' (expected 1)"},
        Mutation{"version: 1\n", "", "version", "missing field"},
        Mutation{"version: 1", "version: one", "version", "expected an integer, got 'one'"},
        // top level
        Mutation{"version: 1", "version: 1\nvesrion: 1", "vesrion", "unknown field"},
        Mutation{"models: ../models", "models: ../models\nmodels: ../other", "models", "duplicate field"},
        Mutation{"grid: {resolution", "grid: {resolution: [", "", "not valid YAML at line 2"},
        // grid
        Mutation{"resolution: 0.05", "resolution: 0", "grid.resolution", "must be in [0.01, 1] m, got '0'"},
        Mutation{"resolution: 0.05", "resolution: 1.5", "grid.resolution", "must be in [0.01, 1]"},
        Mutation{"resolution: 0.05", "resolution: -0.05", "grid.resolution", "must be in [0.01, 1]"},
        Mutation{"resolution: 0.05", "resolution: .nan", "grid.resolution", "not a finite number"},
        Mutation{"resolution: 0.05", "resolution: .inf", "grid.resolution", "not a finite number"},
        Mutation{"resolution: 0.05", "resolution: 1e999", "grid.resolution", "out of range"},
        Mutation{"resolution: 0.05", "resolution: \"0.05\"", "grid.resolution", "expected a number, got the string"},
        Mutation{"resolution: 0.05", "resolution: [0.05]", "grid.resolution", "expected a number, got a sequence"},
        Mutation{"resolution: 0.05", "resolution: 5cm", "grid.resolution", "expected a number, got '5cm'"},
        Mutation{"grid: {", "grid: {resolutoin: 0.1, ", "grid.resolutoin", "unknown field"},
        Mutation{"grid: {resolution: 0.05, bounds: [0.0, -0.5, 6.0, 5.0]}", "grid: 0.05", "grid", "expected a map"},
        Mutation{"bounds: [0.0, -0.5, 6.0, 5.0]", "bounds: [6.0, -0.5, 0.0, 5.0]", "grid.bounds",
                 "xmin 6 must be < xmax 0"},
        Mutation{"bounds: [0.0, -0.5, 6.0, 5.0]", "bounds: [0.0, 5.0, 6.0, -0.5]", "grid.bounds",
                 "ymin 5 must be < ymax -0.5"},
        Mutation{"bounds: [0.0, -0.5, 6.0, 5.0]", "bounds: [0.0, -0.5, 6.0]", "grid.bounds",
                 "expected [xmin, ymin, xmax, ymax]"},
        Mutation{"bounds: [0.0, -0.5, 6.0, 5.0]", "bounds: [0.0, -0.5, 6.0, abc]", "grid.bounds[3]",
                 "expected a number, got 'abc'"},
        Mutation{"bounds: [0.0, -0.5, 6.0, 5.0]", "bounds: [0.0, -0.5, 6000.0, 5000.0]", "grid.bounds", "cells"},
        // samples
        Mutation{"object: 100", "object: 0", "samples.object", "must be an integer in [1, 100000], got '0'"},
        Mutation{"object: 100", "object: 100001", "samples.object", "[1, 100000]"},
        Mutation{"object: 100", "object: 2.5", "samples.object", "expected an integer, got '2.5'"},
        Mutation{"seed: 7", "seed: -1", "samples.seed", "non-negative 64-bit integer, got '-1'"},
        Mutation{"seed: 7", "seed: 1.5", "samples.seed", "non-negative 64-bit integer"},
        Mutation{"seed: 7", "seed: x", "samples.seed", "non-negative 64-bit integer"},
        Mutation{"samples: {", "samples: {objects: 3, ", "samples.objects", "unknown field"},
        // robot
        Mutation{"  pose: [4.5, 3.9, -1.5708]", "  pose: [4.5, 3.9]", "robot.pose", "expected [x, y, yaw]"},
        Mutation{"  pose: [4.5, 3.9, -1.5708]", "  pose: [4.5, 3.9, null]", "robot.pose[2]",
                 "expected a number, got null"},
        Mutation{"  pose: [4.5, 3.9, -1.5708]", "  pose: [4.5, .inf, 0]", "robot.pose[1]", "not a finite number"},
        Mutation{"  pose: [4.5, 3.9, -1.5708]\n", "", "robot.pose", "missing field"},
        Mutation{"  pose: [4.5, 3.9, -1.5708]", "  pose: [4.5, 3.9, -1.5708]\n  posture: 1", "robot.posture",
                 "unknown field"},
        Mutation{"robot:\n  pose: [4.5, 3.9, -1.5708]\n" + kRobotCov + "\n", "", "robot", "missing field"},
        Mutation{kRobotCov, "  covariance: [[0.0016, 0], [0, -0.0016]]", "robot.covariance",
                 "not positive semi-definite"},
        Mutation{kRobotCov, "  covariance: [[0.0016, 0.001], [0, 0.0016]]", "robot.covariance", "not symmetric"},
        Mutation{kRobotCov, "  covariance: [[0.0016, 0, 0], [0, 0.0016, 0]]", "robot.covariance",
                 "must be 2x2 or 3x3, got 2x3"},
        Mutation{kRobotCov, "  covariance: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]",
                 "robot.covariance", "must be 2x2 or 3x3, got 4x4"},
        Mutation{kRobotCov, "  covariance: [[0.0016, 0], [0, 0.0016, 0]]", "robot.covariance[1]", "row has 3"},
        Mutation{kRobotCov, "  covariance: [[0.0016, 0], [0, x]]", "robot.covariance[1][1]",
                 "expected a number, got 'x'"},
        Mutation{kRobotCov, "  covariance: 0.0016", "robot.covariance", "expected a sequence"},
        Mutation{kRobotCov, kRobotCov + "\n  particles: [[4.5, 3.9, 1.0]]", "robot", "not both"},
        Mutation{kRobotCov, "  particles: [[4.5, 3.9, -1.0]]", "robot.particles[0][2]", "must be >= 0, got '-1.0'"},
        Mutation{kRobotCov, "  particles: [[4.5, 3.9, 0.0], [4.5, 3.8, 0]]", "robot.particles",
                 "positive, finite sum"},
        Mutation{kRobotCov, "  particles: [[4.5, 3.9]]", "robot.particles[0]", "expected [x, y, weight]"},
        Mutation{kRobotCov, "  particles: []", "robot.particles", "at least one particle"},
        Mutation{kRobotCov, "  particles: [[4.5, y, 1]]", "robot.particles[0][1]", "expected a number"},
        // tables
        Mutation{"  - name: kitchen_table", "  - name: \"\"", "tables[0].name", "must not be empty"},
        Mutation{"  - name: kitchen_table", "  - name: [a]", "tables[0].name", "expected a string"},
        Mutation{"  - name: round_table", "  - name: kitchen_table", "tables[1].name",
                 "duplicate name 'kitchen_table'"},
        Mutation{"    pose: [3.1, 1.7, 1.5708]", "    pose: [3.1, 1.7]", "tables[0].pose", "expected [x, y, yaw]"},
        Mutation{"    pose: [3.1, 1.7, 1.5708]\n", "", "tables[0].pose", "missing field"},
        Mutation{"    size: [1.2, 0.8]", "    size: [1.2, 0]", "tables[0].size[1]", "must be > 0, got '0'"},
        Mutation{"    size: [1.2, 0.8]", "    size: [1.2]", "tables[0].size", "expected [length, width]"},
        Mutation{"    size: [1.2, 0.8]\n", "", "tables[0]", "needs one of size, polygon or round"},
        Mutation{"    size: [1.2, 0.8]", "    size: [1.2, 0.8]\n    round: {radius: 0.5, sides: 4}", "tables[0]",
                 "only one of size, polygon and round"},
        Mutation{"radius: 0.5, sides: 11", "radius: 0, sides: 11", "tables[1].round.radius", "must be > 0"},
        Mutation{"radius: 0.5, sides: 11", "radius: 0.5, sides: 2", "tables[1].round.sides",
                 "must be an integer in [3, 1000], got '2'"},
        Mutation{"radius: 0.5, sides: 11", "radius: 0.5, sides: 3.5", "tables[1].round.sides",
                 "expected an integer"},
        Mutation{"radius: 0.5, sides: 11", "radius: 0.5", "tables[1].round.sides", "missing field"},
        Mutation{"radius: 0.5, sides: 11", "radius: 0.5, sides: 11, smooth: 1", "tables[1].round.smooth",
                 "unknown field"},
        Mutation{"[[-0.3, -0.3], [0.3, -0.3], [0.0, 0.3]]", "[[-0.3, -0.3], [0.0, 0.3], [0.3, -0.3]]",
                 "tables[2].polygon", "vertices are clockwise"},
        Mutation{"[[-0.3, -0.3], [0.3, -0.3], [0.0, 0.3]]", "[[-0.3, -0.3], [0.3, -0.3]]", "tables[2].polygon",
                 "at least 3 vertices, got 2"},
        Mutation{"[[-0.3, -0.3], [0.3, -0.3], [0.0, 0.3]]", "[[0, 0], [1, 1], [1, 0], [0, 1]]",
                 "tables[2].polygon", "not a simple polygon"},
        Mutation{"[[-0.3, -0.3], [0.3, -0.3], [0.0, 0.3]]", "[[-0.3, -0.3, 0], [0.3, -0.3], [0.0, 0.3]]",
                 "tables[2].polygon[0]", "expected [x, y]"},
        Mutation{"[[-0.3, -0.3], [0.3, -0.3], [0.0, 0.3]]", "[[-0.3, -0.3], [0.3, -0.3], [0.0, .nan]]",
                 "tables[2].polygon[2][1]", "not a finite number"},
        Mutation{"    height: 0.727", "    height: 0", "tables[0].height", "must be > 0"},
        Mutation{"    height: 0.727", "    height: -1", "tables[0].height", "must be > 0, got '-1'"},
        Mutation{"    height: 0.727", "    height: tall", "tables[0].height", "expected a number"},
        Mutation{"    height: 0.727", "    height: 0.727\n    colour: red", "tables[0].colour", "unknown field"},
        Mutation{"    covariance: [[0.0004, 0], [0, 0.0004]]",
                 "    covariance: [[0.0004, 0, 0], [0, 0.0004, 0], [0, 0, 1]]", "tables[0].covariance",
                 "must be 2x2, got 3x3"},
        Mutation{"    covariance: [[0.0004, 0], [0, 0.0004]]", "    covariance: [[0.0004, 0.01], [0.01, 0.0004]]",
                 "tables[0].covariance", "not positive semi-definite"},
        Mutation{"tables:\n  - name: kitchen_table", "tables:\n  - kitchen_table\n  - name: kitchen_table",
                 "tables[0]", "expected a map, got 'kitchen_table'"},
        // obstacles
        Mutation{"size: [0.45, 0.45]", "size: [0.45, -1]", "obstacles[0].size[1]", "must be > 0"},
        Mutation{"size: [0.45, 0.45]", "size: 0.45", "obstacles[0].size", "expected a sequence"},
        Mutation{"size: [0.45, 0.45], ", "", "obstacles[0].size", "missing field"},
        Mutation{"pose: [2.3, 1.1, 0.0], ", "", "obstacles[0].pose", "missing field"},
        Mutation{"pose: [2.3, 1.1, 0.0]", "pose: [2.3, 1.1, yaw]", "obstacles[0].pose[2]", "expected a number"},
        Mutation{"covariance: [[0.0016, 0], [0, 0.0016]]}", "covariance: [[-0.0016, 0], [0, 0.0016]]}",
                 "obstacles[0].covariance", "not positive semi-definite"},
        Mutation{"{name: chair, ", "{name: \"\", ", "obstacles[0].name", "must not be empty"},
        Mutation{"{name: chair, ", "{name: chair, height: 1, ", "obstacles[0].height", "unknown field"},
        Mutation{"obstacles:\n", "obstacles:\n  - {name: chair, pose: [0, 0, 0], size: [1, 1]}\n",
                 "obstacles[1].name", "duplicate name 'chair'"},
        // objects
        Mutation{"    on: kitchen_table", "    on: counter", "objects[0].on", "unknown table 'counter'"},
        Mutation{"    on: kitchen_table\n", "", "objects[0].on", "missing field"},
        Mutation{"  - name: obj2", "  - name: cup1", "objects[1].name", "duplicate name 'cup1'"},
        Mutation{"  - name: cup1", "  - name: \"\"", "objects[0].name", "must not be empty"},
        Mutation{"    pose: [2.9, 1.95, -1.5708]", "    pose: [1.0, 1.0, -1.5708]", "objects[0].pose",
                 "(1, 1) is not on table 'kitchen_table'"},
        Mutation{"    pose: [2.9, 1.95, -1.5708]", "    pose: [2.9, 1.95]", "objects[0].pose", "expected [x, y, yaw]"},
        Mutation{"    pose: [2.9, 1.95, -1.5708]", "    pose: [2.9, null, 0]", "objects[0].pose[1]",
                 "expected a number, got null"},
        Mutation{"    pose: [2.9, 1.95, -1.5708]", "    pose: [2.9, 1.95, .inf]", "objects[0].pose[2]", "not a finite"},
        Mutation{kCupCov, "[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", "objects[0].covariance",
                 "must be 3x3 or 2x2, got 4x4"},
        Mutation{kCupCov, "[[0.0009, 0, 0], [0, 0.0009, 0], [0, 0, -0.04]]", "objects[0].covariance",
                 "not positive semi-definite"},
        Mutation{kCupCov, "[[0.0009, 0, 0], [0, 0.0009, 0], [0, 0, abc]]", "objects[0].covariance[2][2]",
                 "expected a number, got 'abc'"},
        Mutation{"types: {cup: 1.0}", "types: {cup: 0.9}", "objects[0].types", "must sum to 1, they sum to 0.9"},
        Mutation{"types: {cup: 0.45, glass: 0.55}", "types: {cup: 0.45, glass: 0.56}", "objects[1].types",
                 "they sum to 1.01"},
        Mutation{"types: {cup: 1.0}", "types: {}", "objects[0].types", "at least one type"},
        Mutation{"types: {cup: 1.0}", "types: {cup: 1.5}", "objects[0].types.cup", "must be in [0, 1], got '1.5'"},
        Mutation{"types: {cup: 1.0}", "types: {cup: -0.5, glass: 1.5}", "objects[0].types.cup", "[0, 1]"},
        Mutation{"types: {cup: 1.0}", "types: [cup]", "objects[0].types", "expected a map"},
        Mutation{"types: {cup: 1.0}", "types: {cup: 0.5, cup: 0.5}", "objects[0].types.cup", "duplicate type"},
        Mutation{"types: {cup: 1.0}", "types: {cup: yes}", "objects[0].types.cup", "expected a number, got 'yes'"},
        Mutation{"    types: {cup: 1.0}\n", "", "objects[0].types", "missing field"},
        Mutation{"    on: kitchen_table", "    on: kitchen_table\n    colour: red", "objects[0].colour",
                 "unknown field"},
        Mutation{"  - name: cup1", "  - 3\n  - name: cup1", "objects[0]", "expected a map, got '3'"},
        // failures
        Mutation{"failures: [[2.30, 1.50]]", "failures: [[2.30]]", "failures[0]", "expected [x, y]"},
        Mutation{"failures: [[2.30, 1.50]]", "failures: [[2.30, x]]", "failures[0][1]", "expected a number"},
        Mutation{"failures: [[2.30, 1.50]]", "failures: 3", "failures", "expected a sequence"},
        // task
        Mutation{"  arms: [right, left]", "  arms: []", "task.arms", "at least one arm"},
        Mutation{"  arms: [right, left]", "  arms: [right, up]", "task.arms[1]",
                 "unknown arm 'up' (expected right or left)"},
        Mutation{"  arms: [right, left]", "  arms: [right, right]", "task.arms[1]", "duplicate arm"},
        Mutation{"  arms: [right, left]", "  arms: right", "task.arms", "expected a sequence"},
        Mutation{"  w_success: 30", "  w_success: -1", "task.w_success", "must be in [0, 1000000], got '-1'"},
        Mutation{"  w_success: 30", "  w_success: .nan", "task.w_success", "not a finite number"},
        Mutation{"  w_time: 0.1", "  w_time: -0.1", "task.w_time", "must be in [0, 1000000], got '-0.1'"},
        Mutation{"  w_time: 0.1", "  w_time: [1]", "task.w_time", "expected a number"},
        Mutation{"  w_energy: 0.0", "  w_energy: abc", "task.w_energy", "expected a number, got 'abc'"},
        Mutation{"  w_energy: 0.0", "  w_energy: 0.0\n  w_fun: 1", "task.w_fun", "unknown field"},
        Mutation{"  w_energy: 0.0", "  w_energy: 0.0\n  manipulation_s: -5", "task.manipulation_s",
                 "must be in [0, 1000000] s, got '-5'"},
        Mutation{"  w_energy: 0.0", "  w_energy: 0.0\n  manipulation_s: abc", "task.manipulation_s",
                 "expected a number"},
        Mutation{"  w_energy: 0.0", "  w_energy: 0.0\n  two_object_threshold: 1.5", "task.two_object_threshold",
                 "must be in [0, 1], got '1.5'"},
        Mutation{"  w_energy: 0.0", "  w_energy: 0.0\n  two_object_threshold: -0.1", "task.two_object_threshold",
                 "must be in [0, 1]"},
        Mutation{"  w_energy: 0.0", "  w_energy: 0.0\n  two_object_threshold: .nan", "task.two_object_threshold",
                 "not a finite number"},
        // models
        Mutation{"models: ../models", "models: \"\"", "models", "must not be empty"},
        Mutation{"models: ../models", "models: [a]", "models", "expected a string"},
        Mutation{"models: ../models", "models: \"../mo\\0dels\"", "models", "the path contains a NUL byte"},
        // put_down
        Mutation{"put_down: [5.0, 0.8, -1.5708]", "put_down: [5.0, 0.8]", "put_down", "expected [x, y, yaw]"},
        Mutation{"put_down: [5.0, 0.8, -1.5708]", "put_down: [5.0, 0.8, x]", "put_down[2]", "expected a number"},
        // map
        Mutation{"models: ../models", "models: ../models\nmap: office.yaml", "map",
                 "expected {file: <map_server YAML>, unknown: occupied | free}, got 'office.yaml'"},
        Mutation{"models: ../models", "models: ../models\nmap: {unknown: free}", "map.file", "missing field"},
        Mutation{"models: ../models", "models: ../models\nmap: {file: \"\"}", "map.file", "must not be empty"},
        Mutation{"models: ../models", "models: ../models\nmap: {file: o.yaml, unknown: maybe}", "map.unknown",
                 "expected occupied or free, got 'maybe'"},
        Mutation{"models: ../models", "models: ../models\nmap: {file: o.yaml, negate: 1}", "map.negate",
                 "unknown field"}));

TEST(SceneYaml, FieldErrorsCarryTheLine) {
  const std::string msg = sceneErrorOf(mutate(kValid, "  pose: [4.5, 3.9, -1.5708]", "  pose: [4.5, 3.9, up]"));
  EXPECT_NE(msg.find("robot.pose[2]: expected a number, got 'up' (line 5, column 20)"), std::string::npos) << msg;
}

TEST(SceneYaml, WholeFileErrors) {
  EXPECT_NE(sceneErrorOf("").find("scene.yaml: empty document"), std::string::npos);
  EXPECT_NE(sceneErrorOf("just a string").find("scene.yaml: expected a map of scene fields"), std::string::npos);
  EXPECT_NE(sceneErrorOf("[1, 2]").find("expected a map"), std::string::npos);
  EXPECT_NE(sceneErrorOf("version: 1\nrobot: {pose: [0, 0, 0]}\nobjects: 3\n").find("scene.yaml: objects: expected a sequence, got '3'"),
            std::string::npos);
  EXPECT_NE(sceneErrorOf(",").find("scene.yaml: expected one YAML document"), std::string::npos);
  EXPECT_NE(sceneErrorOf(kValid + "---\n" + kValid).find("expected one YAML document, found more"), std::string::npos);
  const std::string syntax = sceneErrorOf("version: 1\nrobot: {pose: [0, 0, 0]\n");
  EXPECT_EQ(syntax.rfind("scene.yaml: not valid YAML at line", 0), 0u) << syntax;
  EXPECT_NE(sceneErrorOf("version: 1\n? [a, b]\n: 1\nrobot: {pose: [0, 0, 0]}\n").find("field names must be strings"),
            std::string::npos);
}

TEST(SceneYaml, PlanSettingsOfTheTaskDefaultAndParse) {
  const Scene a = parseScene(kValid, "scene.yaml");
  EXPECT_EQ(a.task.manipulationSeconds, 20.0);  // dissertation 7.5.2
  EXPECT_EQ(a.task.twoObjectThreshold, 0.85);
  const Scene b = parseScene(
      mutate(kValid, "  w_energy: 0.0", "  w_energy: 0.0\n  manipulation_s: 12.5\n  two_object_threshold: 0.6"),
      "scene.yaml");
  EXPECT_EQ(b.task.manipulationSeconds, 12.5);
  EXPECT_EQ(b.task.twoObjectThreshold, 0.6);
  const Scene c = parseScene(sceneToYaml(b), "roundtrip.yaml");
  EXPECT_EQ(c.task.manipulationSeconds, 12.5);
  EXPECT_EQ(c.task.twoObjectThreshold, 0.6);
}

TEST(SceneYaml, RoundTripOfTheValidScene) {
  const Scene a = parseScene(kValid, "scene.yaml");
  const std::string text = sceneToYaml(a);
  const Scene b = parseScene(text, "roundtrip.yaml");
  expectSameScene(a, b);
  EXPECT_EQ(sceneToYaml(b), text);
  // The short shape spellings come back where they reproduce the outline exactly.
  EXPECT_NE(text.find("size: [1.2, 0.8]"), std::string::npos) << text;
  EXPECT_NE(text.find("round: {radius: 0.5, sides: 11}"), std::string::npos) << text;
  EXPECT_NE(text.find("polygon: [[-0.3, -0.3], [0.3, -0.3], [0, 0.3]]"), std::string::npos) << text;
  EXPECT_NE(text.find("pose: [1.1, 4, null]"), std::string::npos) << text;
}

// Random valid scenes with full-precision numbers survive sceneToYaml -> parseScene bit for bit.
TEST(SceneYaml, RoundTripOfRandomScenes) {
  std::mt19937_64 rng(20110401);
  std::uniform_real_distribution<double> coord(-20.0, 20.0), angle(-kPi, kPi), size(0.2, 3.0), var(0.0, 0.01),
      prob(0.0, 1.0);
  const std::vector<std::string> names{"a", "table 2", "tête", "x:y", "null", "-dash", "'quoted'", "\"dq\"", "1.5",
                                       "tab\there", "#hash", "[b]", "back\\slash", "yes"};
  for (int trial = 0; trial < 200; ++trial) {
    Scene s;
    s.grid.resolution = std::uniform_real_distribution<double>(0.05, 1.0)(rng);
    if (trial % 2 == 0) {
      const double x = coord(rng), y = coord(rng);
      s.grid.bounds = std::array<double, 4>{x, y, x + size(rng) * 5.0, y + size(rng) * 5.0};
    }
    s.samples.objectSamples = 1 + static_cast<int>(rng() % 100000);
    s.samples.seed = rng();
    s.robot.pose = {coord(rng), coord(rng), normalizeAngle(angle(rng))};
    if (trial % 3 == 0) {
      // within the particle kernel's reach of the mean (SceneLimits::maxParticleCells)
      for (int i = 0; i < 5; ++i)
        s.robot.particles.push_back({s.robot.pose.translation() + 0.2 * Vector2(coord(rng), coord(rng)), prob(rng) + 0.01});
    } else {
      const Eigen::Matrix3d l = Eigen::Matrix3d::Random() * 0.05;
      s.robot.covariance = l * l.transpose();
      if (trial % 3 == 1) {
        s.robot.covariance.row(2).setZero();
        s.robot.covariance.col(2).setZero();
      }
    }
    const Pose2 tp{coord(rng) * 0.2, coord(rng) * 0.2, normalizeAngle(angle(rng))};
    switch (trial % 3) {
      case 0: s.tables.push_back(Table::rectangle(names[rng() % names.size()], tp, size(rng), size(rng))); break;
      case 1: s.tables.push_back(Table::round(names[rng() % names.size()], tp, size(rng), 3 + trial % 20)); break;
      default: {
        Table t;
        t.name = names[rng() % names.size()];
        t.pose = tp;
        const double sx = size(rng), sy = size(rng);
        for (const Vector2& v : regularPolygon(1.0, 7)) t.outline.emplace_back(v.x() * sx, v.y() * sy);
        s.tables.push_back(t);
      }
    }
    s.tables[0].height = size(rng);
    if (trial % 2 == 1) s.tables[0].covariance = Matrix2::Identity() * var(rng);
    Obstacle o;
    o.name = names[rng() % names.size()];
    o.pose = {coord(rng), coord(rng), normalizeAngle(angle(rng))};
    o.length = size(rng);
    o.width = size(rng);
    if (trial % 2 == 0) o.covariance = Matrix2::Identity() * var(rng);
    s.obstacles.push_back(o);
    SceneObject obj;
    obj.name = names[rng() % names.size()];
    obj.table = s.tables[0].name;
    obj.position = tp.translation();
    if (trial % 4 != 0) obj.yaw = normalizeAngle(angle(rng));
    const Eigen::Matrix3d l = Eigen::Matrix3d::Random() * 0.1;
    obj.covariance = l * l.transpose();
    const double p = prob(rng);
    obj.types = {{names[rng() % names.size()] + "A", p}, {names[rng() % names.size()] + "B", 1.0 - p}};
    s.objects.push_back(obj);
    s.failures.emplace_back(coord(rng), coord(rng));
    s.task.arms = trial % 2 ? std::vector<Arm>{Arm::Left} : std::vector<Arm>{Arm::Right, Arm::Left};
    s.task.wSuccess = size(rng) * 10;
    s.task.wTime = var(rng);
    s.task.wEnergy = var(rng);
    s.models = trial % 2 ? "../models" : "/abs/models dir";
    if (trial % 2) s.putDown = Pose2{coord(rng), coord(rng), normalizeAngle(angle(rng))};

    SCOPED_TRACE("trial " + std::to_string(trial));
    const std::string text = sceneToYaml(s);
    Scene back;
    try {
      back = parseScene(text, "random.yaml");
    } catch (const InvalidInput& e) {
      FAIL() << e.what() << "\n" << text;
    }
    expectSameScene(s, back);
  }
}

TEST(SceneYaml, TruncatedPrefixesNeverCrash) {
  for (std::size_t n = 0; n <= kValid.size(); ++n) expectSceneParsesOrInvalidInput(kValid.substr(0, n));
}

TEST(SceneYaml, RandomBytesAndMutationsNeverCrash) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 1500; ++trial) {
    std::string text(rng() % 200, '\0');
    for (char& c : text) c = static_cast<char>(rng() % 256);
    expectSceneParsesOrInvalidInput(text);
  }
  // Byte-level mutations of a valid scene reach deep into the schema.
  const std::string alphabet = "0123456789-.,:[]{}~ \n#&*!|>'\"abcnul";
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = kValid;
    for (int k = 0, edits = 1 + static_cast<int>(rng() % 4); k < edits; ++k) {
      const std::size_t pos = rng() % text.size();
      switch (rng() % 3) {
        case 0: text[pos] = alphabet[rng() % alphabet.size()]; break;
        case 1: text.erase(pos, 1 + rng() % 8); break;
        default: text.insert(pos, 1, alphabet[rng() % alphabet.size()]);
      }
    }
    expectSceneParsesOrInvalidInput(text);
  }
}

TEST(SceneYaml, HostileStructuresAreRejected) {
  expectSceneParsesOrInvalidInput(std::string(5000, '[') + std::string(5000, ']'));
  expectSceneParsesOrInvalidInput(std::string(5000, '{'));
  expectSceneParsesOrInvalidInput("version: 1\nrobot: &r {pose: *r}\n");
  expectSceneParsesOrInvalidInput("a: &a [*a, *a]\n");
  expectSceneParsesOrInvalidInput(std::string("version: 1\0robot: x", 19));
  EXPECT_NE(sceneErrorOf("version: 1\nrobot: {pose: [0, 0, 0]}\ntables: [{name: t, pose: [0, 0, 0], round: {radius: 1, "
                    "sides: 1000000000}}]\n")
                .find("tables[0].round.sides: must be an integer in [3, 1000]"),
            std::string::npos);
}

TEST(SceneYaml, ModelsDirectoryIsRelativeToTheScene) {
  Scene s;
  s.models = "../models";
  EXPECT_EQ(modelsDirectory(s, "scenes/kitchen.scene.yaml"), std::filesystem::path("scenes/../models"));
  EXPECT_EQ(modelsDirectory(s, "kitchen.scene.yaml"), std::filesystem::path("../models"));
  s.models = "/opt/arplace/models";
  EXPECT_EQ(modelsDirectory(s, "scenes/kitchen.scene.yaml"), std::filesystem::path("/opt/arplace/models"));
  s.models = "";
  EXPECT_EQ(modelsDirectory(s, "/a/b.yaml"), std::filesystem::path("/a/../models"));
}

TEST(SceneYaml, LoadSceneNamesTheFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "arplace_test_scene_yaml";
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "bad.scene.yaml";
  {
    std::ofstream f(file);
    f << mutate(kValid, "    on: kitchen_table", "    on: counter");
  }
  try {
    loadScene(file);
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": objects[0].on: unknown table 'counter'");
  }
  EXPECT_THROW(loadScene(dir / "missing.scene.yaml"), InvalidInput);
  std::filesystem::remove_all(dir);
}

// A scene on a map: parseScene keeps the file name, loadScene reads the map beside the scene, the
// map's own errors come with the scene's field, and the field survives sceneToYaml.
TEST(SceneYaml, AMapIsReadRelativeToTheSceneByLoadSceneOnly) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "arplace_test_scene_map";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "maps");
  const std::string text = kValid + "map: {file: maps/office.yaml}\n";
  const Scene parsed = parseScene(text, "scene.yaml");
  ASSERT_TRUE(parsed.map.has_value());
  EXPECT_EQ(parsed.map->file, "maps/office.yaml");
  EXPECT_EQ(parsed.map->unknown, UnknownCells::Occupied);  // the default
  EXPECT_EQ(parsed.map->cells, nullptr);
  EXPECT_EQ(parseScene(kValid + "map: {file: o.yaml, unknown: free}\n", "scene.yaml").map->unknown, UnknownCells::Free);
  const std::string again = sceneToYaml(parsed);
  EXPECT_NE(again.find("map: {file: maps/office.yaml, unknown: occupied}"), std::string::npos) << again;
  EXPECT_EQ(sceneToYaml(parseScene(again, "again.yaml")), again);

  std::ofstream(dir / "kitchen.scene.yaml") << text;
  // Without the map: the scene's field, then the map file's own message.
  const std::string missing = [&] {
    try {
      loadScene(dir / "kitchen.scene.yaml");
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_EQ(missing.rfind((dir / "kitchen.scene.yaml").string() + ": map.file: " + (dir / "maps/office.yaml").string() +
                              ": cannot read", 0),
            0u)
      << missing;
  std::ofstream(dir / "maps/office.yaml") << "image: office.pgm\nresolution: 0.1\norigin: [-1, -1, 0]\nnegate: 0\n"
                                             "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir / "maps/office.pgm", std::ios::binary) << std::string("P5 3 2 255\n\x00\xfe\xfe\xfe\xfe\xcd", 17);
  const Scene loaded = loadScene(dir / "kitchen.scene.yaml");
  ASSERT_NE(loaded.map->cells, nullptr);
  EXPECT_EQ(loaded.map->cells->width, 3);
  EXPECT_EQ(loaded.map->cells->at(0, 1), 100);  // the image's top-left pixel
  EXPECT_EQ(loaded.map->cells->at(2, 0), OccupancyMap::kUnknownCell);
  std::filesystem::remove_all(dir);
}

// An object given as a camera detection (dissertation 4.2.1): the scene's camera chain and the
// robot's estimate carry it into the world, to first order (geometry/detection.hpp).
const std::string kDetectionScene = R"(version: 1
samples: {object: 200, seed: 3}
robot:
  pose: [2.2, 1.7, 0]
  covariance: [[0.0004, 0, 0], [0, 0.0004, 0], [0, 0, 0.0009]]
camera: {pan_tilt: [0.2, 0, 1.2, 0, 0, 0], head: [0.05, 0, 0.1, 0, 0, 0]}
tables:
  - {name: t, pose: [3.1, 1.7, 0], size: [0.8, 1.2], height: 0.727}
objects:
  - name: cup
    on: t
    detection:
      pose: [0.45, 0, -0.573, 0, 0, -1.5708]
      covariance: [[SX, 0, 0, 0, 0, 0], [0, SX, 0, 0, 0, 0], [0, 0, 0.0001, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0.01]]
      pan_tilt: [0, 0]
    types: {cup: 1}
)";

std::string detectionScene(const std::string& variance) { return mutate(kDetectionScene, "SX, 0, 0, 0, 0, 0], [0, SX", variance + ", 0, 0, 0, 0, 0], [0, " + variance); }

TEST(SceneYaml, ACameraDetectionBecomesTheObjectsWorldEstimate) {
  const Scene s = parseScene(detectionScene("0.0001"), "det.yaml");
  const SceneObject& cup = s.objects[0];
  // The camera sits at (2.2 + 0.25, 1.7, 1.3) looking along +x: the object is at (2.9, 1.7).
  EXPECT_NEAR(cup.position.x(), 2.9, 1e-12);
  EXPECT_NEAR(cup.position.y(), 1.7, 1e-12);
  ASSERT_TRUE(cup.yaw.has_value());
  EXPECT_NEAR(*cup.yaw, -1.5708, 1e-12);
  // The same numbers as the chain itself gives.
  PanTiltCamera camera;
  Pose6 mount = Pose6::Zero(), head = Pose6::Zero(), seen = Pose6::Zero();
  mount << 0.2, 0, 1.2, 0, 0, 0;
  head << 0.05, 0, 0.1, 0, 0, 0;
  seen << 0.45, 0, -0.573, 0, 0, -1.5708;
  camera.robotToPanTilt = toIsometry(mount);
  camera.headToCamera = toIsometry(head);
  Matrix6 c = Matrix6::Zero();
  c.diagonal() << 0.0001, 0.0001, 0.0001, 0, 0, 0.01;
  const WorldDetection w = detectionToWorld(s.robot.pose, s.robot.covariance, camera.chainAt(0.0, 0.0), seen, c);
  EXPECT_LT((cup.covariance - w.planarCovariance()).cwiseAbs().maxCoeff(), 1e-15);
  // The robot's yaw variance reaches the object's lateral position: 0.7 m away, 0.03 rad adds
  // (0.7 * 0.03)^2 to the variance along y.
  EXPECT_NEAR(cup.covariance(1, 1), 0.0004 + 0.0001 + 0.7 * 0.7 * 0.0009, 1e-9);
  // A detection with a null yaw leaves the yaw unknown.
  EXPECT_FALSE(parseScene(mutate(detectionScene("0.0001"), "-0.573, 0, 0, -1.5708]", "-0.573, 0, 0, null]"), "d.yaml")
                   .objects[0]
                   .yaw.has_value());
}

TEST(SceneYaml, AVaguerDetectionLowersTheBestProbability) {
  const auto best = [](const std::string& variance) {
    const Scene s = parseScene(detectionScene(variance), "det.yaml");
    AnswerOptions o;
    o.diagnose = false;
    return answerQuery(s, test::syntheticCatalog(), {"cup"}, sceneGridGeometry(s), o).report.pMax;
  };
  const double sharp = best("0.0001"), vague = best("0.01");  // 1 cm and 10 cm in the camera frame
  EXPECT_GT(sharp, 0.5);
  EXPECT_LT(vague, sharp - 0.05) << "sharp " << sharp << ", vague " << vague;
}

TEST(SceneYaml, DetectionErrorsNameTheField) {
  const std::string noCamera = mutate(detectionScene("0.0001"), "camera: {pan_tilt: [0.2, 0, 1.2, 0, 0, 0], head: [0.05, 0, 0.1, 0, 0, 0]}\n", "");
  EXPECT_NE(sceneErrorOf(noCamera).find("objects[0].detection: a detection needs the scene's camera"), std::string::npos);
  EXPECT_NE(sceneErrorOf(mutate(detectionScene("0.0001"), "    on: t\n", "    on: t\n    pose: [2.9, 1.7, 0]\n"))
                .find("objects[0]: give either pose and covariance or a detection, not both"),
            std::string::npos);
  EXPECT_NE(sceneErrorOf(mutate(detectionScene("0.0001"), "pan_tilt: [0, 0]", "pan_tilt: [0]"))
                .find("objects[0].detection.pan_tilt: expected [pan, tilt]"),
            std::string::npos);
  EXPECT_NE(sceneErrorOf(detectionScene("-0.01")).find("objects[0].detection.covariance"), std::string::npos);
  EXPECT_NE(sceneErrorOf(mutate(detectionScene("0.0001"), "head: [0.05, 0, 0.1, 0, 0, 0]", "head: [0.05, 0]"))
                .find("camera.head: expected [x, y, z, roll, pitch, yaw]"),
            std::string::npos);
}

// The shipped scenes parse, validate, and describe what docs/scene-format.md says they do.
TEST(SceneYaml, ShippedKitchenScene) {
  const std::filesystem::path path = std::filesystem::path(ARPLACE_SOURCE_DIR) / "scenes/kitchen.scene.yaml";
  const Scene s = loadScene(path);
  EXPECT_NO_THROW(validateScene(s, path.string()));
  EXPECT_EQ(modelsDirectory(s, path), path.parent_path() / "../models");
  ASSERT_NE(s.findTable("kitchen_table"), nullptr);
  const Table& table = *s.findTable("kitchen_table");
  EXPECT_EQ(table.edgeCount(), 4);
  EXPECT_NEAR(s.robot.covariance(0, 0), 0.04 * 0.04, 1e-12);
  EXPECT_EQ(s.task.wSuccess, 30.0);
  EXPECT_EQ(s.task.wTime, 0.0);
  EXPECT_EQ(s.task.wEnergy, 0.0);
  EXPECT_EQ(s.grid.resolution, 0.05);
  EXPECT_EQ(s.samples.objectSamples, 100);
  EXPECT_TRUE(s.putDown.has_value());
  EXPECT_EQ(s.task.manipulationSeconds, 20.0);
  EXPECT_EQ(s.task.twoObjectThreshold, 0.85);
  EXPECT_FALSE(s.obstacles.empty());

  // cup1 stands about 0.2 m from its nearest edge with the handle to the right of a robot there:
  // dpsi = -pi/2 in that edge's relative feature space (docs/design.md §2).
  const SceneObject* cup = s.findObject("cup1");
  ASSERT_NE(cup, nullptr);
  ASSERT_TRUE(cup->yaw.has_value());
  EXPECT_EQ(cup->types, (std::vector<std::pair<std::string, double>>{{"cup", 1.0}}));
  double bestDx = 1e9, bestDpsi = 0.0;
  for (int e = 0; e < table.edgeCount(); ++e) {
    const ObjectInRfs rfs = objectInEdgeFrame(tableEdge(table, e), cup->position, cup->yaw, cup->covariance);
    if (rfs.dx > 0.0 && rfs.dx < bestDx) {
      bestDx = rfs.dx;
      bestDpsi = rfs.dpsi;
    }
  }
  EXPECT_NEAR(bestDx, 0.2, 0.01);
  EXPECT_NEAR(bestDpsi, -kPi / 2.0, 1e-3);

  const SceneObject* obj2 = s.findObject("obj2");
  ASSERT_NE(obj2, nullptr);
  EXPECT_FALSE(obj2->yaw.has_value());
  EXPECT_EQ(obj2->types, (std::vector<std::pair<std::string, double>>{{"cup", 0.45}, {"glass", 0.55}}));
  expectSameScene(s, parseScene(sceneToYaml(s), "again"));
}

TEST(SceneYaml, ShippedTwoTablesScene) {
  const std::filesystem::path path = std::filesystem::path(ARPLACE_SOURCE_DIR) / "scenes/two_tables.scene.yaml";
  const Scene s = loadScene(path);
  ASSERT_EQ(s.tables.size(), 2u);
  const Table* round = nullptr;
  for (const Table& t : s.tables)
    if (t.edgeCount() == 11) round = &t;
  ASSERT_NE(round, nullptr);
  EXPECT_NEAR(round->outline[0].norm(), 0.5, 1e-12);
  bool glassOnRound = false;
  for (const SceneObject& o : s.objects)
    glassOnRound = glassOnRound || (o.table == round->name && o.types.size() == 1 && o.types[0].first == "glass");
  EXPECT_TRUE(glassOnRound);
  // Two modes of particles, far apart.
  ASSERT_GE(s.robot.particles.size(), 40u);
  double total = 0.0;
  for (const Particle& p : s.robot.particles) total += p.weight;
  EXPECT_GT(total, 0.0);
  double maxDistance = 0.0;
  for (const Particle& p : s.robot.particles)
    maxDistance = std::max(maxDistance, (p.position - s.robot.pose.translation()).norm());
  EXPECT_GT(maxDistance, 1.0);
  expectSameScene(s, parseScene(sceneToYaml(s), "again"));
}

TEST(SceneYaml, ShippedScenesSurviveTruncation) {
  for (const char* name : {"scenes/kitchen.scene.yaml", "scenes/two_tables.scene.yaml"}) {
    std::ifstream f(std::filesystem::path(ARPLACE_SOURCE_DIR) / name);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(text.empty()) << name;
    for (std::size_t n = 0; n <= text.size(); n += 7) expectSceneParsesOrInvalidInput(text.substr(0, n));
  }
}

}  // namespace
}  // namespace arplace::io
