#include "commands.hpp"

#include "arplace/io/atomic_file.hpp"
#include "arplace/place/benchmark.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>

namespace arplace::cli {
namespace {

struct BenchArgs {
  std::string json;
  int runs = 100;
  int samples = 100;
};

int runBench(const BenchArgs& args) {
  const std::vector<BenchmarkRow> rows = runFig412Benchmark({0.05, 0.025}, args.samples, args.runs);
  std::printf("ARPlace runtime, one edge, %d object samples, 2 m x 2 m area, %d runs (cf. dissertation Fig. 4.12)\n",
              args.samples, args.runs);
  std::printf("%-12s %-12s %8s %12s %12s %12s %14s %10s\n", "case", "step", "cell [m]", "median [ms]", "p10 [ms]",
              "p90 [ms]", "naive med [ms]", "speed-up");
  nlohmann::json out = {{"rows", nlohmann::json::array()}};
  for (const BenchmarkRow& r : rows) {
    std::printf("%-12s %-12s %8.3f %12.4f %12.4f %12.4f", r.caseName.c_str(), r.step.c_str(), r.resolution,
                r.medianMs, r.p10Ms, r.p90Ms);
    if (r.naiveMedianMs) std::printf(" %14.3f %9.0fx", *r.naiveMedianMs, *r.speedupVsNaive);
    std::printf("\n");
    nlohmann::json row = {{"case", r.caseName}, {"step", r.step},        {"resolution", r.resolution},
                          {"samples", r.samples}, {"median_ms", r.medianMs}, {"p10_ms", r.p10Ms},
                          {"p90_ms", r.p90Ms}};
    if (r.naiveMedianMs) {
      row["naive_median_ms"] = *r.naiveMedianMs;
      row["speedup_vs_naive"] = *r.speedupVsNaive;
    }
    out["rows"].push_back(row);
  }
  if (!args.json.empty()) io::writeFileAtomically(args.json, out.dump(2) + "\n");
  return 0;
}

}  // namespace

Runner addBenchCommand(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub = app.add_subcommand("bench", "per-step runtime table like the dissertation's Fig. 4.12");
  sub->add_option("--json", args->json, "write the rows as JSON");
  sub->add_option("--runs", args->runs, "runs per case (default 100)")->check(CLI::Range(1, 100000));
  sub->add_option("--samples", args->samples, "object samples (default 100)")->check(CLI::Range(1, 100000));
  return [args] { return runBench(*args); };
}

const CommandRegistration registration{"bench", addBenchCommand};

}  // namespace arplace::cli
