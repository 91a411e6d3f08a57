// The uncertainties of issue 15, item 3, through the program on the shipped models: a table's pose
// covariance reaches the objects on it and the robot's yaw variance reaches the place; each lowers
// p* before obstacles, as more uncertainty does in the dissertation (4.3.4, 4.3.5).
#include "support/run_cli.hpp"
#include "support/text.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>

namespace cli_uncertainty_test {  // named: the unity build puts several test files in one unit

using arplace::test::CliRun;
using arplace::test::runCli;
using arplace::test::slurp;

class CliUncertainty : public arplace::test::CliTest {
 protected:
  CliUncertainty() : CliTest("arplace_cli_uncertainty") {}
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    kitchen_ = slurp(copyShippedScene("kitchen.scene.yaml", "kitchen.scene.yaml"));
  }
  // p before obstacles of cup1 in the kitchen with `from` replaced by `to`.
  double basicMax(const std::string& from, const std::string& to) {
    std::ofstream(dir_ / "scenes/variant.scene.yaml") << arplace::test::replacedOnce(kitchen_, from, to);
    const CliRun r = runCli("query " + path("scenes/variant.scene.yaml") + " --object cup1 --no-diagnosis --json -");
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out)["obstacles"]["p_basic_max"].get<double>() : -1.0;
  }
  std::string kitchen_;
};

constexpr const char* kTableCovariance = "    covariance: [[0.0004, 0], [0, 0.0004]]  # sigma 0.02 m once";
constexpr const char* kRobotCovariance = "  covariance: [[0.0016, 0], [0, 0.0016]]   # sigma 0.04 m";

TEST_F(CliUncertainty, AnUncertainTableLowersPStarOfTheObjectsOnIt) {
  const double certain = basicMax(kTableCovariance, "    covariance: [[0, 0], [0, 0]]  #");
  const double vague = basicMax(kTableCovariance, "    covariance: [[0.01, 0], [0, 0.01]]  #");  // sigma 0.1 m
  EXPECT_GT(certain, 0.95);
  EXPECT_LT(vague, certain - 0.05) << certain << " -> " << vague;
}

TEST_F(CliUncertainty, TheRobotsYawVarianceLowersPStar) {
  const double none = basicMax(kRobotCovariance, "  covariance: [[0.0016, 0, 0], [0, 0.0016, 0], [0, 0, 0]]   #");
  const double yaw = basicMax(kRobotCovariance, "  covariance: [[0.0016, 0, 0], [0, 0.0016, 0], [0, 0, 0.04]]   #");
  EXPECT_GT(none, 0.95);
  EXPECT_LT(yaw, none - 0.05) << none << " -> " << yaw;  // sigma 0.2 rad
}

}  // namespace cli_uncertainty_test
