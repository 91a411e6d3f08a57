// Gather configurations: the shipped configs load and have the dissertation's design sizes; every
// field's defaults; strict errors naming file, field, value and position.
#include "arplace/sim/gather_config.hpp"

#include "arplace/base/error.hpp"
#include "arplace/sim/runner_config.hpp"
#include "support/run_cli.hpp"
#include "support/text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

namespace fs = std::filesystem;
using namespace arplace;
using io::parseGatherConfig;

namespace {


const std::string kMinimal =
    "robot: robots/b21r.yaml\n"
    "grasp: side\n"
    "arm: right\n"
    "seed: 3\n"
    "design:\n"
    "  obj_dx: [0.07, 0.27, 0.1]\n"
    "  obj_dpsi: [-2.5, -1.5, 0.5]\n"
    "  rob_dx: [-0.93, -0.13, 0.05]\n"
    "  rob_dy: [-0.30, 0.50, 0.05]\n";

std::string gatherConfigErrorOf(const std::string& yaml) {
  try {
    parseGatherConfig(yaml, "g.yaml", "/base");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GatherConfigYaml, ShippedSideConfigHasTheDissertationsDesign) {
  const io::GatherConfig c = io::loadGatherConfig(test::sourceDir() / "configs" / "gather_side.yaml");
  EXPECT_EQ(c.plan.grasp, "side");
  EXPECT_EQ(c.plan.object, "cup");
  EXPECT_EQ(c.plan.arm, Arm::Right);
  EXPECT_EQ(c.runner, RunnerKind::Mujoco);
  EXPECT_EQ(fs::weakly_canonical(c.robot), fs::weakly_canonical(test::sourceDir() / "robots" / "b21r.yaml"));
  EXPECT_EQ(designPoses(c.plan.design).size(), 64u);
  EXPECT_EQ(designBasePositions(c.plan.design).size(), 693u);
  EXPECT_EQ(expandDesign(c.plan).size(), 44352u);
  const auto psi = rangeValues(c.plan.design.objDpsi, true);
  EXPECT_NEAR(psi.front(), -170.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(psi.back(), -30.0 * kPi / 180.0, 1e-12);
  // Both prefilters of 3.2.2, as the shipped dataset data/side_right.csv.gz was gathered.
  ASSERT_EQ(c.prefilters.size(), 2u);
  EXPECT_EQ(c.prefilters[0].name, "table_distance");
  EXPECT_FALSE(c.prefilters[0].radius);
  EXPECT_EQ(c.prefilters[1].name, "capability_map");
  ASSERT_EQ(c.prefilters[1].maps.size(), 1u);
  EXPECT_EQ(fs::weakly_canonical(c.prefilters[1].maps[0]), fs::weakly_canonical(test::sourceDir() / "maps" / "b21r_right.capmap"));
  EXPECT_EQ(c.prefilters[1].neighbourDirections, 3);
}

TEST(GatherConfigYaml, ShippedTopAndSmokeConfigs) {
  const io::GatherConfig top = io::loadGatherConfig(test::sourceDir() / "configs" / "gather_top.yaml");
  EXPECT_EQ(top.plan.grasp, "top");
  EXPECT_EQ(top.plan.object, "glass");
  EXPECT_EQ(designPoses(top.plan.design).size(), 35u);
  EXPECT_EQ(expandDesign(top.plan).size(), 24255u);
  const io::GatherConfig smoke = io::loadGatherConfig(test::sourceDir() / "configs" / "gather_smoke.yaml");
  EXPECT_EQ(smoke.runner, RunnerKind::Analytic);
  EXPECT_EQ(smoke.plan.object, "cup");  // the default for the side grasp
  EXPECT_EQ(expandDesign(smoke.plan).size(), 9u * 17u * 17u);
}

TEST(GatherConfigYaml, MinimalConfigDefaults) {
  const io::GatherConfig c = parseGatherConfig(kMinimal, "g.yaml", "/base/dir");
  EXPECT_EQ(c.robot, fs::path("/base/dir/robots/b21r.yaml"));
  EXPECT_EQ(c.plan.seed, 3u);
  EXPECT_EQ(c.plan.object, "cup");
  EXPECT_EQ(c.plan.strategy, GatherStrategy::Grid);
  EXPECT_EQ(c.runner, RunnerKind::Mujoco);
  EXPECT_TRUE(c.prefilters.empty());
  EXPECT_EQ(c.plan.design.robDpsi, 0.0);
  EXPECT_EQ(c.plan.design.robDy.first, -0.30);
  EXPECT_EQ(c.plan.design.robDy.step, 0.05);
}

TEST(GatherConfigYaml, EveryOption) {
  const std::string yaml =
      "version: 1\n"
      "robot: /abs/robot.yaml\n"
      "grasp: top\n"
      "arm: left\n"
      "object: knife\n"
      "seed: 18446744073709551615\n"
      "design:\n"
      "  obj_dx: 0.27\n"
      "  rob_dx: [-0.93, -0.13, 0.05]\n"
      "  rob_dy: [-0.30, 0.50, 0.05]\n"
      "  rob_dpsi: 0.1\n"
      "strategy: {human_biased: {centre: [-0.5, 0.1], radius: 0.05, ring: 0.1, follow_object: true, "
      "samples_per_ring: 4}}\n"
      "runner: {analytic: {failure_rate: 0.1, nav_position_sigma: 0.01, nav_heading_sigma: 0.02, "
      "max_heading_error: 0.05, base_radius: 0.3, wall_time: 0.001}}\n"
      "prefilters:\n"
      "  - {table_distance: {radius: 0.3, margin: 0.02}}\n"
      "  - {capability_map: {files: [maps/r.capmap, maps/l.capmap], neighbour_directions: 5}}\n";
  const io::GatherConfig c = parseGatherConfig(yaml, "g.yaml", "/base");
  EXPECT_EQ(c.robot, fs::path("/abs/robot.yaml"));
  EXPECT_EQ(c.plan.arm, Arm::Left);
  EXPECT_EQ(c.plan.object, "knife");
  EXPECT_EQ(c.plan.seed, 18446744073709551615ULL);
  EXPECT_EQ(designPoses(c.plan.design).size(), 1u);  // obj_dpsi omitted: one value, 0
  EXPECT_EQ(c.plan.design.objDpsi.first, 0.0);
  EXPECT_EQ(c.plan.design.robDpsi, 0.1);
  EXPECT_EQ(c.plan.strategy, GatherStrategy::HumanBiased);
  EXPECT_EQ(c.plan.humanBiased.region.size(), 32u);
  EXPECT_EQ(c.plan.humanBiased.ring, 0.1);
  EXPECT_TRUE(c.plan.humanBiased.followObject);
  EXPECT_EQ(c.plan.humanBiased.samplesPerRing, 4);
  EXPECT_EQ(c.runner, RunnerKind::Analytic);
  EXPECT_EQ(c.analytic.failureRate, 0.1);
  EXPECT_EQ(c.analytic.navPositionSigma, 0.01);
  EXPECT_EQ(c.analytic.navHeadingSigma, 0.02);
  EXPECT_EQ(c.analytic.maxHeadingError, 0.05);
  EXPECT_EQ(c.analytic.baseRadius, 0.3);
  EXPECT_EQ(c.analytic.wallTimeS, 0.001);
  ASSERT_EQ(c.prefilters.size(), 2u);
  EXPECT_EQ(*c.prefilters[0].radius, 0.3);
  EXPECT_EQ(c.prefilters[0].margin, 0.02);
  EXPECT_EQ(c.prefilters[1].name, "capability_map");
  ASSERT_EQ(c.prefilters[1].maps.size(), 2u);
  EXPECT_EQ(c.prefilters[1].maps[0], fs::path("/base/maps/r.capmap"));
  EXPECT_EQ(c.prefilters[1].neighbourDirections, 5);
}

TEST(GatherConfigYaml, HumanBiasedRegionAndMujocoOptions) {
  const std::string yaml = kMinimal +
                           "strategy:\n  human_biased:\n    region: [[-0.6, 0.0], [-0.6, 0.1], [-0.5, 0.1], [-0.5, 0.0]]\n"
                           "runner: {mujoco: {nav_position_sigma: 0.03, max_reach_time: 5, lift_height: 0.12, "
                           "table_height: 0.75, nav_heading_sigma: 0.01}}\n";
  const io::GatherConfig c = parseGatherConfig(yaml, "g.yaml", "");
  ASSERT_EQ(c.plan.humanBiased.region.size(), 4u);
  EXPECT_GT(signedArea(c.plan.humanBiased.region), 0.0);  // clockwise input is turned around
  EXPECT_EQ(c.plan.humanBiased.ring, 0.05);
  EXPECT_EQ(c.runner, RunnerKind::Mujoco);
  EXPECT_EQ(c.mujoco.navPositionSigma, 0.03);
  EXPECT_EQ(c.mujoco.maxReachTime, 5.0);
  EXPECT_EQ(c.mujoco.liftHeight, 0.12);
  EXPECT_EQ(c.mujoco.tableHeight, 0.75);
  EXPECT_EQ(c.mujoco.navHeadingSigma, 0.01);
}

// A regular polygon of n vertices of radius 0.05 m around (-0.5, 0.1), as a YAML flow sequence.
std::string regularRegion(int n) {
  std::string out = "[";
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    out += (i ? ", [" : "[") + std::to_string(-0.5 + 0.05 * std::cos(a)) + ", " + std::to_string(0.1 + 0.05 * std::sin(a)) + "]";
  }
  return out + "]";
}

TEST(GatherConfigYaml, ErrorsNameFileFieldAndValue) {
  struct Case {
    std::string yaml;
    std::string expected;
  };
  const Case cases[] = {
      {"", "g.yaml: empty document (expected a map of gather fields)"},
      {"[1, 2", "g.yaml: not valid YAML"},
      {test::replacedOnce(kMinimal, "robot: robots/b21r.yaml\n", ""), "g.yaml: robot: missing field"},
      {kMinimal + "colour: red\n", "g.yaml: colour: unknown field"},
      {test::replacedOnce(kMinimal, "robot: robots/b21r.yaml", "robot: \"robots/b\\0.yaml\""),
       "g.yaml: robot: the path contains a NUL byte"},
      {kMinimal + "seed: 4\n", "g.yaml: seed: duplicate field"},
      {test::replacedOnce(kMinimal, "arm: right", "arm: middle"), "g.yaml: arm: unknown arm 'middle' (expected right or left) (line 3"},
      {test::replacedOnce(kMinimal, "seed: 3", "seed: -3"), "g.yaml: seed: expected a non-negative 64-bit integer, got '-3'"},
      {test::replacedOnce(kMinimal, "seed: 3", "seed: '3'"), "g.yaml: seed: expected a non-negative"},
      {test::replacedOnce(kMinimal, "grasp: side", "grasp: pinch"), "g.yaml: object: missing field (no default object for grasp 'pinch')"},
      {kMinimal + "object: glass\n", "g.yaml: object: the glass is grasped with the top grasp, not 'side'"},
      {kMinimal + "object: spoon\n", "g.yaml: object: unknown object 'spoon'"},
      {test::replacedOnce(kMinimal, "[0.07, 0.27, 0.1]", "[0.27, 0.07, 0.1]"), "g.yaml: design.obj_dx: last 0.07 must be >= first 0.27"},
      {test::replacedOnce(kMinimal, "[0.07, 0.27, 0.1]", "[0.07, 0.27, 0]"), "g.yaml: design.obj_dx[2]: step must be > 0, got '0'"},
      {test::replacedOnce(kMinimal, "[0.07, 0.27, 0.1]", "[0.07, .nan, 0.1]"), "g.yaml: design.obj_dx[1]"},
      {test::replacedOnce(kMinimal, "[0.07, 0.27, 0.1]", "[0.07, 0.27]"), "g.yaml: design.obj_dx: expected [first, last, step] (3 numbers), got 2 entries"},
      {test::replacedOnce(kMinimal, "[-2.5, -1.5, 0.5]", "[-4, 4, 0.5]"), "g.yaml: design.obj_dpsi: an angle range must span less than 2 pi"},
      {test::replacedOnce(kMinimal, "[-0.93, -0.13, 0.05]", "[-1000, 0, 0.00001]"), "g.yaml: design.rob_dx: more than 100000 values"},
      {test::replacedOnce(kMinimal, "  rob_dy: [-0.30, 0.50, 0.05]\n", ""), "g.yaml: design.rob_dy: missing field"},
      {kMinimal + "strategy: spiral\n", "g.yaml: strategy: unknown strategy 'spiral'"},
      {kMinimal + "strategy: human_biased\n", "g.yaml: strategy: human_biased needs parameters"},
      {kMinimal + "strategy: {human_biased: {ring: 0.05}}\n", "g.yaml: strategy.human_biased: give either region"},
      {kMinimal + "strategy: {human_biased: {centre: [0, 0], radius: -1}}\n", "g.yaml: strategy.human_biased.radius: must be > 0"},
      {kMinimal + "strategy: {human_biased: {region: [[0, 0], [1, 1], [1, 0], [0, 1]]}}\n", "strategy.human_biased.region: not a simple polygon"},
      {kMinimal + "strategy: {human_biased: {region: [[0, 0], [1, 1]]}}\n", "strategy.human_biased.region: a region needs at least 3"},
      {kMinimal + "strategy: {human_biased: {region: " + regularRegion(1001) + "}}\n",
       "strategy.human_biased.region: a region has at most 1000 vertices, got 1001"},
      {test::replacedOnce(test::replacedOnce(test::replacedOnce(kMinimal, "rob_dx: [-0.93, -0.13, 0.05]", "rob_dx: [-1, 0, 0.0001]"),
                       "rob_dy: [-0.30, 0.50, 0.05]", "rob_dy: [0, 0.01, 0.0001]"),
               "obj_dx: [0.07, 0.27, 0.1]", "obj_dx: [0.07, 0.07, 0.1]") +  // 3 poses x 1010101 bases
           "strategy: {human_biased: {centre: [-0.5, 0.1], radius: 0.05}}\n",
       "g.yaml: strategy.human_biased: explores at most 10^6 base positions per object pose, the design has 1010101"},
      {test::replacedOnce(test::replacedOnce(kMinimal, "rob_dx: [-0.93, -0.13, 0.05]", "rob_dx: [-1, 0, 0.001]"), "rob_dy: [-0.30, 0.50, 0.05]",
               "rob_dy: [0, 0.6, 0.001]"),  // 9 poses x 1001 x 601 base positions
       "g.yaml: design: more than 5000000 episodes ("},
      {kMinimal + "runner: bullet\n", "g.yaml: runner: unknown runner 'bullet'"},
      {kMinimal + "runner: {analytic: {failure_rate: 2}}\n", "g.yaml: runner.analytic.failure_rate: must be in [0, 1], got '2'"},
      {kMinimal + "runner: {analytic: {speed: 2}}\n", "g.yaml: runner.analytic.speed: unknown field"},
      {kMinimal + "runner: {mujoco: {lift_height: 0}}\n", "g.yaml: runner.mujoco.lift_height: must be > 0"},
      {kMinimal + "prefilters: [bump]\n", "g.yaml: prefilters[0]: unknown prefilter 'bump'"},
      {kMinimal + "prefilters: [table_distance, table_distance]\n", "g.yaml: prefilters[1]: duplicate prefilter"},
      {kMinimal + "prefilters: [capability_map]\n", "g.yaml: prefilters[0].capability_map: needs the map file"},
      {kMinimal + "prefilters: [{table_distance: {radius: 0}}]\n", "g.yaml: prefilters[0].table_distance.radius: must be > 0"},
      {kMinimal + "version: 2\n", "g.yaml: version: unsupported version '2'"},
      {test::replacedOnce(kMinimal, "grasp: side", "grasp: top") + "runner: analytic\nobject: knife\n", ""},
  };
  for (const Case& c : cases) {
    const std::string message = gatherConfigErrorOf(c.yaml);
    if (c.expected.empty()) {
      EXPECT_EQ(message, "") << c.yaml;
    } else {
      EXPECT_NE(message.find(c.expected), std::string::npos) << "got: " << message << "\nexpected: " << c.expected;
    }
  }
  EXPECT_THROW(io::loadGatherConfig("/no/such/config.yaml"), InvalidInput);
}

// The `runner` field on its own (sim/runner_config.hpp): the parser the gather and the evaluation
// configs share, and the factory of the runner it names.
TEST(RunnerConfig, ParsesEitherRunnerWithItsOptionsAndMakesItsFactory) {
  const auto parse = [](const std::string& yaml) {
    return io::yaml::parseDocument(yaml, "r.yaml", "a runner", [](const io::yaml::Reader& r, const YAML::Node& n) {
      RunnerConfig config;
      parseRunnerConfig(r, n, "runner", config);
      return config;
    });
  };
  const RunnerConfig analytic = parse("{analytic: {failure_rate: 0.2, wall_time: 0.001}}");
  EXPECT_EQ(analytic.runner, RunnerKind::Analytic);
  EXPECT_EQ(analytic.analytic.failureRate, 0.2);
  EXPECT_EQ(analytic.analytic.wallTimeS, 0.001);
  EXPECT_EQ(analytic.analytic.baseRadius, AnalyticRunnerOptions{}.baseRadius);  // defaults kept
  EXPECT_EQ(parse("mujoco").runner, RunnerKind::Mujoco);
  EXPECT_EQ(parse("{mujoco: {lift_height: 0.2}}").mujoco.liftHeight, 0.2);
  EXPECT_EQ(parse("{mujoco: }").mujoco.liftHeight, MujocoEpisodeOptions{}.liftHeight);
  EXPECT_EQ(toString(RunnerKind::Analytic), "analytic");
  EXPECT_EQ(toString(RunnerKind::Mujoco), "mujoco");
  const auto error = [&](const std::string& yaml) {
    try {
      parse(yaml);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("gazebo").find("r.yaml: runner: unknown runner 'gazebo' (expected mujoco or analytic)"), std::string::npos);
  EXPECT_NE(error("{mujoco: {}, analytic: {}}").find("r.yaml: runner: give exactly one runner"), std::string::npos);
  EXPECT_NE(error("{analytic: {wall_time: 61}}").find("r.yaml: runner.analytic.wall_time: must be at most 60 s"),
            std::string::npos);

  // The factory makes the runner the config names (the analytic one needs no robot file).
  const EpisodeRunnerFactory factory = makeRunnerFactory(analytic, RobotDescription{});
  ASSERT_TRUE(static_cast<bool>(factory));
  const std::unique_ptr<EpisodeRunner> runner = factory();
  EXPECT_NE(dynamic_cast<AnalyticEpisodeRunner*>(runner.get()), nullptr);
}
