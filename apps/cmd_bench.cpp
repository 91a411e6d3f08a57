#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/catalog_yaml.hpp"
#include "arplace/io/gsm_json.hpp"
#include "arplace/pipeline/session.hpp"
#include "fixtures/benchmark.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace arplace::cli {
namespace {

// The office cases take about a second per step: at most this many runs each.
constexpr int kMaxOfficeRuns = 10;

struct BenchArgs {
  std::string json;
  std::string cases = "all";
  int runs = 100;
  int samples = 100;
  std::string models = "models";
};

// The table of the rows on stdout, with what each case measures.
void printTable(const BenchArgs& args, const std::vector<BenchmarkRow>& rows, const std::string& shippedSide,
                const std::string& sessionModels) {
  std::printf("ARPlace runtimes, %d runs per case, one core (cf. dissertation Figs. 4.12, 5.12; 5.3, 5.8)\n", args.runs);
  std::printf("single_edge: one edge, %d object samples, 2 m x 2 m; obstacles_kitchen: 10 pieces of furniture, exact\n"
              "convolution with the pose uncertainty; query_*: the bench kitchen, 6 m x 5 m, obstacles included\n",
              args.samples);
  if (!shippedSide.empty())
    std::printf("single_edge: the synthetic side model (as in session 1); single_edge_shipped: the same case on %s\n",
                shippedSide.c_str());
  if (!sessionModels.empty())
    std::printf("case_study_step, session_*: the chapter-7 kitchen (two objects, two types, two arms, four edges,\n"
                "obstacles, travel time, plans A-E) on %s; session_* are incremental updates;\n"
                "office_*: the same in a 50 m x 50 m office on its map (at most %d runs); grid size and session\n"
                "memory below the table\n",
                sessionModels.c_str(), kMaxOfficeRuns);
  std::printf("%-28s %-12s %8s %12s %12s %12s %14s %10s %14s\n", "case", "step", "cell [m]", "median [ms]", "p10 [ms]",
              "p90 [ms]", "naive med [ms]", "speed-up", "dissert. [ms]");
  for (const BenchmarkRow& r : rows) {
    std::printf("%-28s %-12s %8.3f %12.4f %12.4f %12.4f", r.caseName.c_str(), r.step.c_str(), r.resolution, r.medianMs,
                r.p10Ms, r.p90Ms);
    if (r.naiveMedianMs)
      std::printf(" %14.3f %9.0fx", *r.naiveMedianMs, *r.speedupVsNaive);
    else
      std::printf(" %14s %10s", "", "");
    if (r.dissertationMs) std::printf(" %14.2f", *r.dissertationMs);
    std::printf("\n");
  }
  bool sized = false;
  for (const BenchmarkRow& r : rows)
    if (r.cells && r.step == "overall") {
      if (!sized) std::printf("world grids and session memory:\n");
      sized = true;
      std::printf("  %-26s %6.1f m x %6.1f m, %9zu cells, %10.0f states settled, session ", r.caseName.c_str(),
                  *r.widthM, *r.heightM, *r.cells, r.statesSettled.value_or(0.0));
      if (r.sessionMemoryMb)
        std::printf("%7.1f MB\n", *r.sessionMemoryMb);
      else
        std::printf("memory unknown (malloc statistics unavailable)\n");
    }
  std::printf("dissertation figures:\n");
  std::string last;
  for (const BenchmarkRow& r : rows)
    if (r.dissertationMs && r.step == "overall" && r.caseName != last) {
      std::printf("  %s: %s\n", r.caseName.c_str(), r.dissertationNote.c_str());
      last = r.caseName;
    }
}

// The rows as `bench --json` writes them (docs/design.md §6).
nlohmann::json rowsJson(const std::vector<BenchmarkRow>& rows) {
  nlohmann::json out = {{"rows", nlohmann::json::array()}};
  for (const BenchmarkRow& r : rows) {
    nlohmann::json row = {{"case", r.caseName}, {"step", r.step},        {"resolution", r.resolution},
                          {"samples", r.samples}, {"median_ms", r.medianMs}, {"p10_ms", r.p10Ms},
                          {"p90_ms", r.p90Ms}};
    if (r.naiveMedianMs) {
      row["naive_median_ms"] = *r.naiveMedianMs;
      row["speedup_vs_naive"] = *r.speedupVsNaive;
    }
    if (r.dissertationMs) {
      row["dissertation_ms"] = *r.dissertationMs;
      row["dissertation_note"] = r.dissertationNote;
    }
    if (r.cells) {
      row["width_m"] = *r.widthM;
      row["height_m"] = *r.heightM;
      row["cells"] = *r.cells;
    }
    if (r.sessionMemoryMb) row["session_memory_mb"] = *r.sessionMemoryMb;
    if (r.statesSettled) row["states_settled"] = *r.statesSettled;
    out["rows"].push_back(row);
  }
  return out;
}

int runBench(const BenchArgs& args) {
  if (args.cases != "all" && args.cases != "single_edge" && args.cases != "refinements" && args.cases != "session" &&
      args.cases != "office")
    throw InvalidInput("arplace bench", "--cases",
                       "expected all, single_edge, refinements, session or office, got '" + args.cases + "'");
  const bool toStdout = checkOutputOptions({{"--json", args.json}});
  std::vector<BenchmarkRow> rows;
  std::string shippedSide;
  if (args.cases == "all" || args.cases == "single_edge") {
    rows = runFig412Benchmark({0.05, 0.025}, args.samples, args.runs);
    // The same case on the shipped learned side model, when it is there.
    const std::filesystem::path sideModel = std::filesystem::path(args.models) / "side_right.gsm.json";
    if (std::filesystem::exists(sideModel)) {
      const GeneralizedSuccessModel model = io::loadModel(sideModel);
      const std::vector<BenchmarkRow> more =
          runFig412Benchmark({0.05, 0.025}, args.samples, args.runs, &model, "single_edge_shipped");
      rows.insert(rows.end(), more.begin(), more.end());
      shippedSide = sideModel.string();
    }
  }
  if (args.cases == "all" || args.cases == "refinements") {
    const std::vector<BenchmarkRow> more = runRefinementBenchmark(args.runs);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  std::string sessionModels;
  const bool session = args.cases == "all" || args.cases == "session";
  const bool office = args.cases == "all" || args.cases == "office";
  if (session || office) {
    // The case study on the shipped models when they are there, else the in-code synthetic ones.
    ModelCatalog catalog;
    if (std::filesystem::exists(std::filesystem::path(args.models) / "catalog.yaml")) {
      catalog = io::loadCatalog(args.models);
      sessionModels = args.models + "/catalog.yaml";
    } else {
      catalog = makeBenchCatalog();
      sessionModels = "the in-code synthetic models (no " + args.models + "/catalog.yaml)";
    }
    if (session) {
      const std::vector<BenchmarkRow> more = runSessionBenchmark(catalog, args.runs);
      rows.insert(rows.end(), more.begin(), more.end());
    }
    if (office) {
      const std::vector<BenchmarkRow> more = runOfficeBenchmark(catalog, std::min(args.runs, kMaxOfficeRuns));
      rows.insert(rows.end(), more.begin(), more.end());
    }
  }
  if (!toStdout) printTable(args, rows, shippedSide, sessionModels);
  if (!args.json.empty()) io::writeFileAtomically(args.json, rowsJson(rows).dump(2) + "\n");
  return 0;
}

}  // namespace

Runner addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "per-step runtime table like the dissertation's Fig. 4.12, and the refinements");
  sub->add_option("--json", args->json, "write the rows as JSON ('-' for stdout)");
  sub->add_option("--runs", args->runs, "runs per case (default 100)")->check(CLI::Range(1, 100000));
  sub->add_option("--samples", args->samples, "object samples of the single-edge case (default 100)")
      ->check(CLI::Range(1, 100000));
  sub->add_option("--cases", args->cases,
                  "all (default), single_edge (Fig. 4.12), refinements, session (the chapter-7 case study) or office "
                  "(the case study in a 50 m x 50 m office, at most 10 runs)");
  sub->add_option("--models", args->models, "model directory of the session cases (default models)");
  return [args] { return runBench(*args); };
}

const CommandRegistration benchRegistration{"bench", addBenchCommand};

}  // namespace arplace::cli
