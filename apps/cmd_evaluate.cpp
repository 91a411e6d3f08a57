// arplace evaluate CONFIG [--out DIR] [--jobs N] [--json FILE] [--trials N] [--sweeps LIST] [--quiet]
// Strategy comparisons in the simulator with statistics (DESIGN.md §6, docs/evaluation.md): the
// placement study of dissertation 4.5 (ARPLACE, FIXED, INVERSE_REACHABILITY, NEAREST_REACHABLE
// under growing object and robot uncertainty), written as DIR/summary.json, DIR/report.md,
// DIR/placement_trials.csv and DIR/placement_<sweep>.png.
#include "commands.hpp"

#include "arplace/error.hpp"
#include "arplace/eval/config.hpp"
#include "arplace/eval/placement.hpp"
#include "arplace/eval/report.hpp"
#include "arplace/io/atomic_file.hpp"

#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>

namespace arplace::cli {
namespace {

struct EvaluateArgs {
  std::string config;
  std::string out = "evaluation/results";
  int jobs = 1;
  std::string json;
  int trials = 0;
  std::string sweeps;
  bool quiet = false;
};

std::string pValueText(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, p < 1e-3 ? "%.2e" : "%.4f", p);
  return buf;
}

int runEvaluate(const EvaluateArgs& args) {
  if (args.jobs < 1 || args.jobs > 1024) throw InvalidInput("--jobs", "", "must be in [1, 1024], got " + std::to_string(args.jobs));
  if (args.trials < 0 || args.trials > 1000000)
    throw InvalidInput("--trials", "", "must be in [1, 1000000], got " + std::to_string(args.trials));
  EvaluationConfig config = loadEvaluationConfig(args.config);
  PlacementConfig& placement = *config.placement;
  if (args.trials > 0) placement.trials = args.trials;
  if (!args.sweeps.empty()) {
    std::vector<SweepLevel> kept;
    std::stringstream list(args.sweeps);
    std::string name;
    std::vector<std::string> names;
    while (std::getline(list, name, ',')) {
      if (name != "object" && name != "robot" && name != "both")
        throw InvalidInput("--sweeps", "", "unknown sweep '" + name + "' (expected object, robot, both)");
      names.push_back(name);
    }
    for (const SweepLevel& l : placement.levels)
      for (const std::string& n : names)
        if (toString(l.sweep) == n) kept.push_back(l);
    if (kept.empty()) throw InvalidInput("--sweeps", "", "none of '" + args.sweeps + "' is in " + args.config);
    placement.levels = kept;
  }
  const EvaluationSetup setup = prepareEvaluation(config);
  const PlacementConfig& p = *setup.config.placement;

  PlacementRunOptions options;
  options.jobs = args.jobs;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  const long perTrial = static_cast<long>(p.strategies.size());
  if (!args.quiet) {
    options.progress = [tty, perTrial](long done, long total) {
      if (!tty && done != total && done % 50 != 0) return;
      std::fprintf(stderr, "%sevaluate: %ld/%ld trials (%ld episodes)%s", tty ? "\r" : "", done, total, done * perTrial,
                   tty ? "   " : "\n");
      std::fflush(stderr);
    };
  }
  const PlacementResults results = runPlacementEvaluation(p, setup.resources(), setup.runnerFactory, options);
  if (!args.quiet && tty) std::fputc('\n', stderr);
  const EvaluationFiles files = writeEvaluationOutputs(args.out, setup, results);

  if (args.json != "-") {
    std::printf("evaluate %s: %zu levels x %d trials x %zu strategies in %.1f s (%d jobs)\n", args.config.c_str(),
                p.levels.size(), p.trials, p.strategies.size(), results.wallS, results.jobs);
    std::printf("%-6s %-9s %-9s %-22s %8s %8s %s\n", "sweep", "sigma_obj", "sigma_rob", "strategy", "success", "ci95", "p_vs_arplace");
    for (const PlacementCell& c : results.cells) {
      char ci[32];
      std::snprintf(ci, sizeof ci, "%.2f-%.2f", c.interval.low, c.interval.high);
      std::printf("%-6s %-9.3f %-9.3f %-22s %3ld/%-4ld %9s %s\n", std::string(toString(c.sweepLevel.sweep)).c_str(),
                  c.sweepLevel.sigmaObj, c.sweepLevel.sigmaRob, std::string(toString(c.strategy)).c_str(), c.successes,
                  c.trials, ci, c.vsArplace ? pValueText(c.vsArplace->pValue).c_str() : "-");
    }
    std::printf("report: %s\nsummary: %s\n", files.report.string().c_str(), files.summary.string().c_str());
  }
  if (!args.json.empty()) {
    const std::string text = placementSummaryJson(setup, results);
    if (args.json == "-")
      std::fwrite(text.data(), 1, text.size(), stdout);
    else
      io::writeFileAtomically(args.json, text);
  }
  return 0;
}

}  // namespace

Runner addEvaluateCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* sub = app.add_subcommand("evaluate", "strategy comparisons in the simulator with statistics (dissertation 4.5)");
  sub->add_option("config", args->config, "evaluation configuration (evaluation/*.yaml)")->required();
  sub->add_option("--out", args->out, "directory for summary.json, report.md, trials and pictures (default evaluation/results)");
  sub->add_option("--jobs", args->jobs, "worker threads, one simulator each; results do not depend on it (default 1)");
  sub->add_option("--json", args->json, "also write summary.json here ('-' for stdout)");
  sub->add_option("--trials", args->trials, "override the trials per strategy and level of the config");
  sub->add_option("--sweeps", args->sweeps, "run only these sweeps of the config (comma list of object, robot, both)");
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  return [args] { return runEvaluate(*args); };
}

const CommandRegistration registration{"evaluate", addEvaluateCommand};

}  // namespace arplace::cli
