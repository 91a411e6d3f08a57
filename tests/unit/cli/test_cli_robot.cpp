// `arplace robot info` (docs/design.md §9): the arms of a robot file as kinematic chains, the
// JSON of io::robotInfoJson, and a missing file exiting 2 naming it.
#include "arplace/base/types.hpp"
#include "support/run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <string>

namespace cli_robot_test {  // named: the unity build puts several test files in one unit

using arplace::test::CliRun;
using arplace::test::runCli;

const std::string kB21r = std::string(ARPLACE_SOURCE_DIR) + "/robots/b21r.yaml";

TEST(CliRobot, InfoListsBothArmsOfTheB21rAsSixJointChains) {
  if (arplace::test::cliProgram().empty()) GTEST_SKIP() << "built without the arplace program";
  const CliRun run = runCli("robot info " + kB21r + " --json -");
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["name"], "b21r");
  EXPECT_EQ(j["base_link"], "base_link");
  ASSERT_EQ(j["arms"].size(), 2u);
  for (const nlohmann::json& arm : j["arms"]) {
    EXPECT_EQ(arm["dof"], 6);
    EXPECT_EQ(arm["tip_link"], arm["name"].get<std::string>() + "_tool");
    EXPECT_EQ(arm["joints"][0], arm["name"].get<std::string>() + "_joint1");
    EXPECT_DOUBLE_EQ(arm["limits"][2][1].get<double>(), 135.0 * arplace::kPi / 180.0);  // Fig. A.4: joint 3 +-135 deg
    // The link lengths after the first joint (d = 0.227, 0.261, 0.31, 0.192 m) and the tool 0.08 m.
    EXPECT_NEAR(arm["reach"].get<double>(), 0.227 + 0.261 + 0.31 + 0.192 + 0.08, 1e-12);
  }
  EXPECT_EQ(j["arms"][0]["side"], "right");
  EXPECT_EQ(j["arms"][1]["side"], "left");
  const CliRun table = runCli("robot info " + kB21r);
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_NE(table.out.find("right (right arm): 6 DOF from base_link to right_tool"), std::string::npos) << table.out;
}

TEST(CliRobot, AMissingRobotFileExitsTwoNamingIt) {
  if (arplace::test::cliProgram().empty()) GTEST_SKIP() << "built without the arplace program";
  const CliRun run = runCli("robot info /nonexistent/robot.yaml");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.err.find("/nonexistent/robot.yaml"), std::string::npos) << run.err;
}

}  // namespace cli_robot_test
