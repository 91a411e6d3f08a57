// The command-line contract of docs/design.md §6, on the real `arplace` program: exit codes, one-line
// errors naming file and field, outputs, nothing half-written.
#include "arplace/io/grid_json.hpp"
#include "support/run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ARPLACE_HAS_ASAN 1
#endif
#endif
#ifndef ARPLACE_HAS_ASAN
#define ARPLACE_HAS_ASAN 0
#endif

namespace fs = std::filesystem;

namespace {

using arplace::test::CliRun;
using arplace::test::slurp;



class Cli : public arplace::test::CliTest {
 protected:
  Cli() : CliTest("arplace_cli") {}
  void SetUp() override {
    CliTest::SetUp();
    if (IsSkipped()) return;
    copyShippedScene("kitchen.scene.yaml", "kitchen.scene.yaml");
  }
  std::string scene() const { return (dir_ / "scenes" / "kitchen.scene.yaml").string(); }
  void replaceInScene(const std::string& from, const std::string& to) {
    std::string text = slurp(scene());
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << from;
    text.replace(pos, from.size(), to);
    std::ofstream(scene()) << text;
  }
};

TEST_F(Cli, HelpExitsZeroForTheProgramAndEverySubcommand) {
  for (const char* args : {"--help", "query --help", "bench --help"}) {
    const CliRun r = arplace::test::runCli(args);
    EXPECT_EQ(r.code, 0) << args;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << args << ": " << r.out;
  }
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(arplace::test::runCli("").code, 2);
  EXPECT_EQ(arplace::test::runCli("frobnicate").code, 2);
  EXPECT_EQ(arplace::test::runCli("query").code, 2);
  EXPECT_EQ(arplace::test::runCli("query " + scene() + " --no-such-flag").code, 2);
}

TEST_F(Cli, QueryWritesJsonGridAndPicture) {
  const fs::path json = dir_ / "r.json", grid = dir_ / "g.json", png = dir_ / "p.png";
  const CliRun r = arplace::test::runCli("query " + scene() + " --object cup1 --json " + json.string() + " --grid " + grid.string() +
                    " --png " + png.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  for (const char* k : {"x", "y", "yaw", "p", "utility", "arm", "edge", "grasp", "scheme"})
    EXPECT_TRUE(j["best"].contains(k)) << k;
  EXPECT_TRUE(j["best"]["found"].get<bool>());
  EXPECT_GT(j["best"]["p"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["p_max"].get<double>(), j["best"]["p"].get<double>());  // w_time = w_energy = 0
  EXPECT_TRUE(j["diagnosis"].is_string());
  EXPECT_TRUE(j["timing_ms"].contains("overall"));
  const arplace::Grid g = arplace::io::gridFromJson(slurp(grid), grid.string());
  // The grid's maximum is the reported p_max, at the reported best cell.
  const arplace::CellValue best = arplace::argmax(g);
  EXPECT_NEAR(best.value, j["p_max"].get<double>(), 1e-6);
  const arplace::Vector2 c = g.geometry().cellCentre(best.ix, best.iy);
  EXPECT_NEAR(c.x(), j["best"]["x"].get<double>(), 1e-9);
  EXPECT_NEAR(c.y(), j["best"]["y"].get<double>(), 1e-9);
  EXPECT_GT(fs::file_size(png), 1000u);
  EXPECT_EQ(slurp(png).substr(1, 3), "PNG");
}

TEST_F(Cli, JsonToStdout) {
  const CliRun r = arplace::test::runCli("query " + scene() + " --object cup1 --json -");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j;
  EXPECT_NO_THROW(j = nlohmann::json::parse(r.out));
  EXPECT_TRUE(j.contains("best"));
}

TEST_F(Cli, MissingSceneFileExitsTwoNamingTheFile) {
  const CliRun r = arplace::test::runCli("query " + (dir_ / "nope.scene.yaml").string() + " --object cup1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("nope.scene.yaml"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(Cli, BadSceneFieldExitsTwoNamingFileAndFieldAndWritesNothing) {
  replaceInScene("resolution: 0.05", "resolution: -0.05");
  const fs::path json = dir_ / "r.json";
  const CliRun r = arplace::test::runCli("query " + scene() + " --object cup1 --json " + json.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("kitchen.scene.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("grid.resolution"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json));
}

TEST_F(Cli, UnknownObjectOrTypeExitsTwoNamingTheSceneFile) {
  // Both are found while answering, not while reading the scene: the message still names its file.
  const CliRun r = arplace::test::runCli("query " + scene() + " --object teapot");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("kitchen.scene.yaml: objects: no object named 'teapot'"), std::string::npos) << r.err;
  replaceInScene("types: {cup: 1.0}", "types: {teapot: 1.0}");
  const CliRun type = arplace::test::runCli("query " + scene() + " --object cup1");
  EXPECT_EQ(type.code, 2);
  EXPECT_NE(type.err.find("kitchen.scene.yaml: objects.cup1.types.teapot: type unknown to the model catalog"),
            std::string::npos)
      << type.err;
}

TEST_F(Cli, BrokenModelExitsThreeNamingTheModelFile) {
  std::ofstream(dir_ / "models" / "side_right.gsm.json") << "{\"format\": \"arplace-gsm\", \"version\": 2}";
  const CliRun r = arplace::test::runCli("query " + scene() + " --object cup1");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("side_right.gsm.json"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("version"), std::string::npos) << r.err;
}

TEST_F(Cli, BenchWritesRowsWithOverallAndSpeedup) {
  const fs::path json = dir_ / "b.json";
  // The cases this test checks; `bench` without --cases adds the office ones, about a second per
  // step (tests/unit/fixtures/test_office_benchmark.cpp runs them, uninstrumented).
  const CliRun r = arplace::test::runCli("bench --cases single_edge --runs 3 --json " + json.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(slurp(json));
  int overall = 0, singleEdgeOverall = 0;
  for (const auto& row : j["rows"]) {
    for (const char* k : {"case", "step", "resolution", "samples", "median_ms", "p90_ms"}) EXPECT_TRUE(row.contains(k));
    if (row["step"] != "overall") continue;
    ++overall;
    // docs/design.md §6: the single-edge case's overall rows carry the naive reference and the speed-up.
    if (row["case"] == "single_edge") {
      ++singleEdgeOverall;
      ASSERT_TRUE(row.contains("naive_median_ms"));
      EXPECT_GT(row["speedup_vs_naive"].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(singleEdgeOverall, 2);  // 5 cm and 2.5 cm
  EXPECT_GE(overall, singleEdgeOverall);

  // The session cases carry their world grid (docs/design.md §10) and the session's memory.
  const CliRun s = arplace::test::runCli("bench --cases session --runs 1 --json " + json.string());
  ASSERT_EQ(s.code, 0) << s.err;
  int sized = 0;
  const nlohmann::json session = nlohmann::json::parse(slurp(json));
  for (const auto& row : session["rows"]) {
    if (row["case"] != "case_study_step" || row["step"] != "overall") continue;
    ++sized;
    EXPECT_DOUBLE_EQ(row["width_m"].get<double>(), 5.0);
    EXPECT_DOUBLE_EQ(row["height_m"].get<double>(), 4.5);
    EXPECT_EQ(row["cells"].get<int>(), 9000);
#if defined(__SANITIZE_ADDRESS__) || ARPLACE_HAS_ASAN
    EXPECT_FALSE(row.contains("session_memory_mb"));  // ASan's allocator: malloc cannot say
#else
    EXPECT_GT(row["session_memory_mb"].get<double>(), 0.0);
#endif
  }
  EXPECT_EQ(sized, 1);
}

}  // namespace
