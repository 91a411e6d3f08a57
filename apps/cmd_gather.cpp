// arplace gather CONFIG --store FILE [--shard I/N] [--jobs N] [--json FILE] [--report DIR] [--limit N]
// Runs the experience episodes of a gather configuration into an experience store (resumable;
// progress on stderr), docs/gathering.md.
#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/experience_store.hpp"
#include "arplace/io/robot_yaml.hpp"
#include "arplace/render/experience_png.hpp"
#include "arplace/sim/analytic_runner.hpp"
#include "arplace/sim/capability_map.hpp"
#include "arplace/sim/capability_map_file.hpp"
#include "arplace/sim/gather.hpp"
#include "arplace/sim/gather_config.hpp"
#include "arplace/sim/runner_config.hpp"
#include "arplace/sim/mujoco_episode.hpp"
#include "arplace/sim/table_prefilter.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <utility>
#include <iostream>
#include <memory>
#include <unistd.h>

namespace arplace::cli {
namespace {

// The largest --limit: above the size of any design (docs/gathering.md), so no limit in effect.

struct GatherArgs {
  std::string config;
  std::string store;
  std::string shard = "0/1";
  int jobs = 1;
  long limit = 0;
  std::string json;
  std::string report;
  bool quiet = false;
  bool mpi = false;
};

// The rank and size of this process under mpirun, from the environment the launcher sets
// (OpenMPI: OMPI_COMM_WORLD_RANK/SIZE; MPICH and Hydra: PMI_RANK/PMI_SIZE), or nullopt.
std::optional<GatherShard> mpiShardFromEnvironment() {
  const auto read = [](const char* name) -> std::optional<int> {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') return std::nullopt;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (*end != '\0' || n < 0 || n > 1000000) return std::nullopt;
    return static_cast<int>(n);
  };
  for (const auto& [rankName, sizeName] :
       {std::pair{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"}, std::pair{"PMI_RANK", "PMI_SIZE"}}) {
    const auto rank = read(rankName), size = read(sizeName);
    if (rank && size && *size >= 1 && *rank < *size) return GatherShard{*rank, *size};
  }
  return std::nullopt;
}

std::string clock(double seconds) {
  if (!(seconds >= 0.0) || !std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

int runGather(const GatherArgs& args) {
  const io::GatherConfig config = io::loadGatherConfig(args.config);
  GatherShard shard = parseShard(args.shard);
  std::string jsonPath = args.json;
  if (args.mpi) {
    // MPI mode: rank r of N processes the shard r/N and all ranks write the one store (SQLite's
    // locking serialises the batches), so the run leaves one merged store; no MPI library needed.
    if (args.shard != "0/1") throw InvalidInput("--mpi", "", "give either --mpi or --shard, not both");
    if (!args.report.empty())
      throw InvalidInput("--report", "", "not with --mpi: rerun without --mpi and with --report once all ranks are done");
    const std::optional<GatherShard> rank = mpiShardFromEnvironment();
    if (!rank)
      throw InvalidInput("--mpi", "",
                         "not started by mpirun (no OMPI_COMM_WORLD_RANK/SIZE or PMI_RANK/SIZE in the environment)");
    shard = *rank;
    if (!jsonPath.empty() && jsonPath != "-" && shard.count > 1) jsonPath += ".rank" + std::to_string(shard.index);
  }
  requireInRange("--jobs", args.jobs, 1, kMaxJobs);
  requireInRange("--limit", args.limit, 0, kMaxGatherLimit);
  const bool toStdout = checkOutputOptions({{"--json", args.json}}, {{"--report", args.report}});
  const RobotDescription robot = io::loadRobot(config.robot);
  const std::vector<std::unique_ptr<Prefilter>> owned = io::makePrefilters(config, robot, args.config);
  std::vector<const Prefilter*> prefilters;
  for (const auto& p : owned) prefilters.push_back(p.get());

  const EpisodeRunnerFactory factory = makeRunnerFactory(config, robot);

  io::ExperienceStore store(args.store);
  GatherOptions options;
  options.jobs = args.jobs;
  options.shard = shard;
  options.limit = args.limit;
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  bool printed = false;
  if (!args.quiet) {
    options.progress = [&](const GatherProgress& p) {
      const double percent = p.total > 0 ? 100.0 * static_cast<double>(p.done) / static_cast<double>(p.total) : 100.0;
      std::fprintf(stderr, "%sgather%s: %ld/%ld%s (%.1f%%), %.1f rows/s, elapsed %s, ETA %s%s", tty ? "\r" : "",
                   args.mpi ? (" rank " + std::to_string(shard.index)).c_str() : "", p.done,
                   p.total, config.plan.strategy == GatherStrategy::HumanBiased ? "+" : "", percent, p.ratePerS,
                   clock(p.elapsedS).c_str(), clock(p.etaS).c_str(), tty ? "   " : "\n");
      std::fflush(stderr);
      printed = true;
    };
    options.progressIntervalS = 0.5;
  }
  const GatherSummary summary = gather(config.plan, factory, prefilters, store, options);
  if (printed && tty) std::fputc('\n', stderr);

  if (!toStdout) {
    std::printf("gather %s (shard %d/%d) into %s\n%s", args.config.c_str(), shard.index, shard.count, args.store.c_str(),
                formatGatherSummary(summary).c_str());
  }
  if (!jsonPath.empty()) {
    nlohmann::json j;
    j["config"] = args.config;
    j["store"] = args.store;
    j["shard"] = {shard.index, shard.count};
    j["grasp"] = config.plan.grasp;
    j["arm"] = std::string(toString(config.plan.arm));
    j["object"] = config.plan.object;
    j["runner"] = std::string(toString(config.runner));
    j["strategy"] = config.plan.strategy == GatherStrategy::Grid ? "grid" : "human_biased";
    j.update(nlohmann::json::parse(gatherSummaryJson(summary)));
    j["store_rows"] = store.count();
    io::writeFileAtomically(jsonPath, j.dump(2) + "\n");
  }
  if (!args.report.empty()) {
    const std::vector<Experience> rows = designRows(config.plan, store);
    const std::string title = "Gathering report: " + config.plan.grasp + " grasp, " + std::string(toString(config.plan.arm)) +
                              " arm, " + config.plan.object + " (" + args.config + ", " +
                              (config.runner == RunnerKind::Analytic ? "analytic stand-in runner" : "MuJoCo runner") + ")";
    createOutputDirectory(args.report, "--report");
    const render::GatherReportFiles files = render::writeGatherReport(args.report, rows, title);
    if (!toStdout)
      std::printf("report: %s (%zu pictures)\n", files.summary.string().c_str(), files.pictures.size());
  }
  return 0;
}

}  // namespace

Runner addGatherCommand(CLI::App& app) {
  auto args = std::make_shared<GatherArgs>();
  CLI::App* sub = app.add_subcommand("gather", "run experience episodes into a store (resumable; progress on stderr)");
  sub->add_option("config", args->config, "gather configuration (configs/gather_*.yaml)")->required();
  sub->add_option("--store", args->store, "experience store (SQLite file, created if missing)")->required();
  sub->add_option("--shard", args->shard, "process shard I of N: every request whose index % N == I (default 0/1)");
  sub->add_option("--jobs", args->jobs, "worker threads, one episode runner each, in [1, 1024] (default 1)");
  sub->add_option("--limit", args->limit, "stop after this many new rows, in [0, 1e9] (0: no limit); rerun to resume");
  sub->add_option("--json", args->json, "write the counts as JSON ('-' for stdout)");
  sub->add_option("--report", args->report, "write pictures per object pose and summary.md into this directory");
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  sub->add_flag("--mpi", args->mpi,
                "under mpirun: rank r of N gathers shard r/N into the one store (--json FILE gets .rank<r>)");
  return [args] { return runGather(*args); };
}

const CommandRegistration gatherRegistration{"gather", addGatherCommand};

}  // namespace arplace::cli
