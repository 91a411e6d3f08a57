// `arplace demo`: the chapter-7 case study runs on the shipped models and scenes, writes the
// report and one picture per step, and its plan choice flips when the chair appears (7.6).
#include "support/run_cli.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

namespace arplace::test {
namespace {

class CliDemo : public CliTest {
 protected:
  CliDemo() : CliTest("arplace_cli_demo") {}
  std::string scenes() const { return (sourceDir() / "scenes" / "case_study").string(); }
};

TEST_F(CliDemo, WritesTheReportAndOnePicturePerStepAndTheChairFlipsThePlan) {
  const std::string out = path("out");
  const CliRun r = runCli("demo --out " + out + " --scenes " + scenes() + " --json " + path("demo.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("step 7"), std::string::npos) << r.out;

  const std::string report = slurp(out + "/report.md");
  ASSERT_FALSE(report.empty());
  for (const char* heading : {"Fig. 7.15", "Fig. 7.17", "Fig. 7.18", "## Step 1", "## Step 7", "## Models"})
    EXPECT_NE(report.find(heading), std::string::npos) << heading;
  // The dissertation's numbers are beside ours.
  for (const char* theirs : {"33.6", "21.8", "292.6", "<3.10, 2.65>"}) EXPECT_NE(report.find(theirs), std::string::npos) << theirs;

  const nlohmann::json j = nlohmann::json::parse(slurp(path("demo.json")));
  EXPECT_EQ(j, nlohmann::json::parse(slurp(out + "/demo.json")));
  ASSERT_EQ(j["steps"].size(), 7u);
  for (const auto& step : j["steps"]) {
    const std::string picture = step["picture"].get<std::string>();
    const std::string png = slurp(out + "/" + picture);
    ASSERT_GT(png.size(), 8u) << picture;
    EXPECT_EQ(png.substr(1, 3), "PNG") << picture;
    EXPECT_NE(report.find("](" + picture + ")"), std::string::npos) << picture << " not in the report";
  }
  // Incremental: the chair (step 6) resamples no object pose; the handle (step 7) only obj1.
  EXPECT_EQ(j["steps"][5]["recomputed"]["object_arplaces"], 0);
  EXPECT_EQ(j["steps"][5]["recomputed"]["occupancy"], 1);
  EXPECT_EQ(j["steps"][6]["recomputed"]["object_arplaces"], 1);
  // Plans exist from the second object on; the chair on the two-object place flips the choice
  // from grasping both at once (E) to one at a time.
  ASSERT_TRUE(j["steps"][4].contains("best_plan"));
  ASSERT_TRUE(j["steps"][5].contains("best_plan"));
  EXPECT_EQ(j["steps"][4]["best_plan"], "E");
  EXPECT_NE(j["steps"][5]["best_plan"], "E");
  EXPECT_FALSE(j["steps"][6].contains("best_plan"));  // obj2 is in the gripper: one object left
}

TEST_F(CliDemo, MissingScenesAreInvalidInput) {
  const CliRun r = runCli("demo --out " + path("out") + " --scenes " + path("nowhere"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("01_enter_kitchen.scene.yaml"), std::string::npos) << r.err;
}

TEST_F(CliDemo, Help) {
  const CliRun r = runCli("demo --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--out"), std::string::npos);
}

}  // namespace
}  // namespace arplace::test
