// `arplace learn` on the real program: stores (CSV and SQLite), model file, report, exit codes.
#include "arplace/io/experience_store.hpp"
#include "arplace/io/gsm_json.hpp"

#include "support/run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace arplace {
namespace {

using CliResult = test::CliRun;

CliResult runCli(const std::string& args) { return test::runCli(args); }

/// Successes inside a disc that moves with dx_obj and dy with dpsi_obj; the top grasp ignores yaw.
std::vector<Experience> discExperience(const std::string& grasp) {
  std::vector<Experience> rows;
  for (double dx : {0.1, 0.25, 0.4})
    for (double dpsi : {-2.2, -1.6, -1.0})
      for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= 24; ++j) {
          Experience e;
          e.grasp = grasp;
          e.objDx = dx;
          e.objDpsi = dpsi;
          e.robDx = -1.1 + 0.05 * i;
          e.robDy = -0.5 + 0.05 * j;
          const double cy = grasp == "top" ? 0.1 : 0.1 + 0.15 * (dpsi + 1.6);
          const bool inside = std::hypot(e.robDx - (dx - 0.75), e.robDy - cy) <= 0.2;
          e.outcome = inside ? Outcome::Success : Outcome::Failure;
          e.reason = inside ? "" : "unreachable_ik";
          e.simSeed = 1;
          rows.push_back(e);
        }
  return rows;
}

class CmdLearn : public test::CliTest {
 protected:
  CmdLearn() : CliTest("arplace_cmd_learn") {}
};

TEST_F(CmdLearn, LearnsFromCsvWithReportAndJson) {
  std::vector<Experience> rows = discExperience("side");
  for (const Experience& e : discExperience("top")) rows.push_back(e);
  io::writeExperienceCsv(rows, path("store.csv"));
  const CliResult r = runCli("learn --store " + path("store.csv") + " --grasp side --arm right --out " + path("side.gsm.json") +
                       " --report " + path("report") + " --jobs 2 --json " + path("summary.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("learned side"), std::string::npos) << r.out;
  const GeneralizedSuccessModel m = io::loadModel(path("side.gsm.json"));
  EXPECT_EQ(m.features.size(), 2u);
  EXPECT_EQ(m.training.poses, 9);
  EXPECT_EQ(m.training.svmKernel, "rbf");
  EXPECT_DOUBLE_EQ(m.training.svmC, 40.0);
  EXPECT_GT(m.training.svmGamma, 0.0);
  ASSERT_TRUE(m.training.holdoutAccuracy.has_value());
  EXPECT_GT(*m.training.holdoutAccuracy, 0.95);
  for (const char* f : {"report.md", "boundaries.png", "aligned.png", "modes.png"})
    EXPECT_TRUE(fs::exists(dir_ / "report" / f)) << f;
  std::ifstream md(dir_ / "report" / "report.md");
  std::stringstream ss;
  ss << md.rdbuf();
  EXPECT_NE(ss.str().find("**Overall**"), std::string::npos);
  EXPECT_NE(ss.str().find("0. Read the experience store"), std::string::npos);
  std::ifstream js(path("summary.json"));
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["poses"].get<int>(), 9);
  EXPECT_TRUE(j["timing_s"].contains("Overall"));

  // The top grasp from the same file is orientation-free.
  const CliResult top = runCli("learn --store " + path("store.csv") + " --grasp top --out " + path("top.gsm.json") + " --no-evaluation");
  ASSERT_EQ(top.code, 0) << top.err;
  EXPECT_EQ(io::loadModel(path("top.gsm.json")).features, std::vector<std::string>{"dx_obj"});
}

TEST_F(CmdLearn, LearnsFromSqliteStore) {
  {
    io::ExperienceStore store(path("store.db"));
    ASSERT_GT(store.insert(discExperience("side")), 0);
  }
  const CliResult r = runCli("learn --store " + path("store.db") + " --grasp side --out " + path("m.gsm.json") + " --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["boundaries"].get<int>(), 9);
  EXPECT_TRUE(fs::exists(path("m.gsm.json")));
}

TEST_F(CmdLearn, BadInputExitsTwoWithOneLine) {
  const std::string out = " --out " + path("m.gsm.json");
  CliResult r = runCli("learn --store " + path("missing.db") + " --grasp side" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing.db"), std::string::npos) << r.err;
  std::ofstream(path("bad.csv")) << "grasp,arm,oops\nside,right,1\n";
  r = runCli("learn --store " + path("bad.csv") + " --grasp side" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.csv"), std::string::npos) << r.err;
  io::writeExperienceCsv({}, path("empty.csv"));
  r = runCli("learn --store " + path("empty.csv") + " --grasp side" + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no experience"), std::string::npos) << r.err;
  std::ofstream(path("garbage.db")) << "this is not a database, just some text that is long enough to be read\n";
  r = runCli("learn --store " + path("garbage.db") + " --grasp side" + out);
  EXPECT_EQ(r.code, 2) << r.err;
  io::writeExperienceCsv(discExperience("side"), path("ok.csv"));
  EXPECT_EQ(runCli("learn --store " + path("ok.csv") + " --grasp side --energy 1.5" + out).code, 2);
  EXPECT_EQ(runCli("learn --store " + path("ok.csv") + " --grasp side --arm middle" + out).code, 2);
  EXPECT_EQ(runCli("learn --store " + path("ok.csv") + " --grasp knife" + out).code, 2);
  EXPECT_FALSE(fs::exists(path("m.gsm.json")));  // nothing written on failure
  EXPECT_EQ(runCli("learn --help").code, 0);
}

}  // namespace
}  // namespace arplace
