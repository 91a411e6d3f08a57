// arplace evaluate CONFIG [--out DIR] [--jobs N] [--json FILE] [--trials N] [--sweeps LIST]
//                         [--studies LIST] [--quiet]
// Strategy comparisons in the simulator with statistics (docs/evaluation.md): the studies of
// eval/study.hpp that the config has, one after the other (the placement study of dissertation
// 4.5, the utility study of 6.3.6, the two-object study of 5.6.3.3, the exploration study of 3.5),
// written as DIR/summary.json, DIR/report.md and each study's tables and charts; each study's
// table on stdout.
#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/eval/config.hpp"
#include "arplace/eval/placement.hpp"
#include "arplace/eval/report.hpp"
#include "arplace/eval/study.hpp"
#include "arplace/io/atomic_file.hpp"

#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace arplace::cli {
namespace {

// The most trials per strategy and level --trials accepts.
constexpr int kMaxTrials = 1000000;

struct EvaluateArgs {
  std::string config;
  std::string out = "evaluation/results";
  int jobs = 1;
  std::string json;
  int trials = 0;
  std::string sweeps;
  std::string studies;
  bool quiet = false;
};

// The entries of a comma list ("a,b" -> a, b; "a,,b" keeps the empty one).
std::vector<std::string> commaList(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) out.push_back(name);
  return out;
}

// --trials and --sweeps: the placement study's trials per level and the sweeps it keeps.
void applyPlacementOptions(const EvaluateArgs& args, EvaluationConfig& config) {
  if (!config.placement) {
    if (args.trials > 0 || !args.sweeps.empty())
      throw InvalidInput(args.trials > 0 ? "--trials" : "--sweeps", "", "only for the placement study");
    return;
  }
  PlacementConfig& placement = *config.placement;
  if (args.trials > 0) placement.trials = args.trials;
  if (args.sweeps.empty()) return;
  const std::vector<std::string> names = commaList(args.sweeps);
  for (const std::string& name : names)
    if (name != "object" && name != "robot" && name != "both")
      throw InvalidInput("--sweeps", "", "unknown sweep '" + name + "' (expected object, robot, both)");
  std::vector<SweepLevel> kept;
  for (const SweepLevel& l : placement.levels)
    for (const std::string& n : names)
      if (toString(l.sweep) == n) kept.push_back(l);
  if (kept.empty()) throw InvalidInput("--sweeps", "", "none of '" + args.sweeps + "' is in " + args.config);
  placement.levels = kept;
}

// A study's progress on stderr: "evaluate <study>: done/total <units>", rewritten in place on a
// terminal; elsewhere one line every study.progressEvery() units and at the end.
std::function<void(long, long)> progressLine(bool tty, const Study& study, const EvaluationSetup& setup) {
  return [tty, &study, &setup](long done, long total) {
    if (!tty && done != total && done % study.progressEvery() != 0) return;
    std::fprintf(stderr, "%sevaluate %s: %ld/%ld %s%s", tty ? "\r" : "", std::string(study.name()).c_str(),
                 done, total, study.progressUnits(setup, done).c_str(), tty ? "   " : "\n");
    std::fflush(stderr);
  };
}

int runEvaluate(const EvaluateArgs& args) {
  requireInRange("--jobs", args.jobs, 1, kMaxJobs);
  requireInRange("--trials", args.trials, 0, kMaxTrials);
  const bool toStdout = checkOutputOptions({{"--json", args.json}}, {{"--out", args.out}});
  EvaluationConfig config = loadEvaluationConfig(args.config);
  if (!args.studies.empty()) selectStudies(config, commaList(args.studies), args.config, "--studies");
  applyPlacementOptions(args, config);
  const EvaluationSetup setup = prepareEvaluation(config);
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  EvaluationResults all;
  for (const Study* study : evaluationStudies()) {
    if (!study->configured(setup.config)) continue;
    StudyRunOptions options;
    options.jobs = args.jobs;
    if (!args.quiet) options.progress = progressLine(tty, *study, setup);
    study->run(setup, options, all);
    if (!args.quiet && tty) std::fputc('\n', stderr);
  }
  createOutputDirectory(args.out, "--out");
  const EvaluationFiles files = writeEvaluationOutputs(args.out, setup, all);
  if (!toStdout) {
    for (const Study* study : evaluationStudies())
      if (study->ran(setup, all)) study->printTable(setup, all, stdout);
    std::printf("report: %s\nsummary: %s\n", files.report.string().c_str(), files.summary.string().c_str());
  }
  if (!args.json.empty()) io::writeFileAtomically(args.json, evaluationSummaryJson(setup, all));
  return 0;
}

}  // namespace

Runner addEvaluateCommand(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* sub = app.add_subcommand(
      "evaluate", "strategy comparisons in the simulator with statistics (dissertation 4.5)");
  sub->add_option("config", args->config, "evaluation configuration (evaluation/*.yaml)")->required();
  sub->add_option("--out", args->out,
                  "directory for summary.json, report.md, trials and pictures (default evaluation/results)");
  sub->add_option("--jobs", args->jobs,
                  "worker threads, one simulator each, in [1, 1024]; results do not depend on it (default 1)");
  sub->add_option("--json", args->json, "also write summary.json here ('-' for stdout)");
  sub->add_option("--trials", args->trials, "override the trials per strategy and level of the config, in [1, 1000000] (0: the config's)");
  sub->add_option("--sweeps", args->sweeps,
                  "run only these sweeps of the config (comma list of object, robot, both)");
  sub->add_option(
      "--studies", args->studies,
      "run only these studies of the config (comma list of placement, utility, two_objects, exploration)");
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  return [args] { return runEvaluate(*args); };
}

const CommandRegistration evaluateRegistration{"evaluate", addEvaluateCommand};

}  // namespace arplace::cli
