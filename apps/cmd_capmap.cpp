// `arplace capmap build|query|info`: capability maps of a robot's arms (Zacharias et al. 2007;
// dissertation 3.2.2; docs/capability-map.md).
//
//   arplace capmap build --robot FILE --arm right --out FILE [--voxel 0.05] [--directions 64]
//                        [--rolls 4] [--jobs N] [--seed S] [--restarts R] [--json FILE]
//   arplace capmap query --map FILE --tool X,Y,Z --approach AX,AY,AZ [--roll R]
//                        [--base DX,DY,YAW] [--robot FILE] [--json FILE]
//   arplace capmap info --map FILE [--json FILE]
#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/robot_yaml.hpp"
#include "arplace/sim/capability_map.hpp"
#include "arplace/sim/capability_map_file.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <thread>

namespace arplace::cli {
namespace {

// Random IK starts per sample (docs/reliability.md): a map has up to millions of samples.

struct CapmapArgs {
  // build
  std::string robot;
  std::string arm = "right";
  std::string out;
  double voxel = 0.05;
  int directions = 64;
  int rolls = 4;
  int jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::uint64_t seed = 1;
  int restarts = CapabilityMapOptions{}.restarts;
  bool quiet = false;
  // query / info
  std::string map;
  std::string tool;
  std::string approach;
  double roll = 0.0;
  std::string base;
  std::string json;
};

/// "A,B,C" -> three finite numbers; `option` names the flag in errors.
Eigen::Vector3d parseTriple(const std::string& text, const std::string& option, const std::string& meaning) {
  Eigen::Vector3d v;
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    if ((i < 2) != (comma != std::string::npos))
      throw InvalidInput("", option, "expected " + meaning + ", got '" + text + "'");
    const std::string part = text.substr(start, i < 2 ? comma - start : std::string::npos);
    char* end = nullptr;
    v[i] = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || !std::isfinite(v[i]))
      throw InvalidInput("", option, "expected " + meaning + " as three finite numbers, got '" + text + "'");
    start = comma + 1;
  }
  return v;
}

void writeJson(const nlohmann::json& j, const std::string& path) {
  if (!path.empty()) io::writeFileAtomically(path, j.dump(2) + "\n");
}

nlohmann::json headerJson(const CapabilityMap& map) { return nlohmann::json::parse(io::capabilityMapHeaderJson(map)); }

int runBuild(const CapmapArgs& args) {
  if (args.robot.empty()) throw InvalidInput("", "--robot", "required");
  if (args.out.empty()) throw InvalidInput("", "--out", "required");
  const RobotDescription robot = io::loadRobot(args.robot);
  const std::optional<Arm> side = armFromString(args.arm);
  if (!side) throw InvalidInput("", "--arm", "expected 'right' or 'left', got '" + args.arm + "'");
  const ArmDescription* arm = &io::requireArm(robot, *side, args.robot);
  requireInRange("--jobs", args.jobs, 1, kMaxJobs);
  requireInRange("--restarts", args.restarts, 0, kMaxIkRestarts);
  const bool toStdout = checkOutputOptions({{"--out", args.out}, {"--json", args.json}});

  CapabilityMapOptions options;
  options.voxelSize = args.voxel;
  options.directions = args.directions;
  options.rolls = args.rolls;
  options.jobs = args.jobs;
  options.seed = args.seed;
  options.restarts = args.restarts;
  std::mutex printMutex;
  const auto start = std::chrono::steady_clock::now();
  if (!args.quiet) {
    options.progress = [&](std::size_t done, std::size_t total) {
      std::lock_guard<std::mutex> lock(printMutex);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = done > 0 ? elapsed * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
      std::fprintf(stderr, "\rcapmap: %zu/%zu directions x rolls, %.0f s, ETA %.0f s   ", done, total, elapsed, eta);
      if (done == total) std::fprintf(stderr, "\n");
    };
  }
  CapabilityMapBuildStats stats;
  const CapabilityMap map = buildCapabilityMap(*arm, robot.name, options, &stats);
  io::saveCapabilityMap(map, args.out);

  const CapabilityMapHeader& h = map.header();
  if (!toStdout) {
    std::printf("capability map of %s/%s: %d x %d x %d voxels of %.3f m, %d directions x %d rolls%s\n", h.robot.c_str(),
              h.arm.c_str(), h.dims[0], h.dims[1], h.dims[2], h.voxelSize, h.directions, h.rolls,
              h.rollFree ? " (roll-free wrist)" : "");
    std::printf("%zu samples: %zu beyond reach, %zu solved by IK (%zu LMA runs), %zu reachable (%.1f%%); %.1f s on %d threads\n",
              stats.samples, stats.pruned, stats.ikSamples, stats.ikAttempts, stats.reachable,
              100.0 * map.reachableFraction(), stats.seconds, args.jobs);
  }
  nlohmann::json j = headerJson(map);
  j["file"] = args.out;
  j["build"] = {{"seconds", stats.seconds},   {"jobs", args.jobs},          {"pruned", stats.pruned},
                {"ik_samples", stats.ikSamples}, {"ik_attempts", stats.ikAttempts}, {"reachable", stats.reachable}};
  writeJson(j, args.json);
  return 0;
}

int runQuery(const CapmapArgs& args) {
  if (args.map.empty()) throw InvalidInput("", "--map", "required");
  if (args.tool.empty()) throw InvalidInput("", "--tool", "required");
  if (args.approach.empty()) throw InvalidInput("", "--approach", "required");
  const CapabilityMap map = io::loadCapabilityMap(args.map);
  if (!args.robot.empty()) {
    const RobotDescription robot = io::loadRobot(args.robot);
    requireCompatible(map, robot, io::requireArm(robot, map.header().side, args.robot), args.map);
  }
  const Eigen::Vector3d position = parseTriple(args.tool, "--tool", "X,Y,Z [m]");
  const Eigen::Vector3d approach = parseTriple(args.approach, "--approach", "AX,AY,AZ");
  if (approach.norm() < 1e-9) throw InvalidInput("", "--approach", "must not be the zero vector");
  if (!std::isfinite(args.roll)) throw InvalidInput("", "--roll", "not a finite number");
  BasePose2 base;
  if (!args.base.empty()) {
    const Eigen::Vector3d b = parseTriple(args.base, "--base", "DX,DY,YAW (m, m, rad)");
    base = {b.x(), b.y(), b.z()};
  }
  const CapabilityAnswer a = queryCapability(map, position, approach, args.roll, base);
  const CapabilityLookup& l = a.nearest;
  if (!checkOutputOptions({{"--json", args.json}}))
    std::printf("tool in base frame (%.3f, %.3f, %.3f): %s (nearest sample: %s, %.3f m from the voxel centre, %.3f rad from "
              "the direction); score %.2f, reachability index %.2f\n",
              a.toolInBase.x(), a.toolInBase.y(), a.toolInBase.z(), a.reachable ? "reachable" : "unreachable",
              !l.inside ? "outside the map" : (l.reachable ? "reachable" : "unreachable"), l.positionError,
              l.directionError, a.score.score, a.score.index);
  writeJson(nlohmann::json::parse(io::capabilityAnswerJson(a)), args.json);
  return 0;
}

int runInfo(const CapmapArgs& args) {
  if (args.map.empty()) throw InvalidInput("", "--map", "required");
  const CapabilityMap map = io::loadCapabilityMap(args.map);
  const CapabilityMapHeader& h = map.header();
  if (!checkOutputOptions({{"--json", args.json}}))
    std::printf("%s: robot %s, arm %s, %d x %d x %d voxels of %.3f m from (%.3f, %.3f, %.3f), %d directions x %d rolls, "
              "%.1f%% reachable\n",
              args.map.c_str(), h.robot.c_str(), h.arm.c_str(), h.dims[0], h.dims[1], h.dims[2], h.voxelSize,
              h.origin.x(), h.origin.y(), h.origin.z(), h.directions, h.rolls, 100.0 * map.reachableFraction());
  writeJson(headerJson(map), args.json);
  return 0;
}

}  // namespace

Runner addCapmapCommand(CLI::App& app) {
  auto args = std::make_shared<CapmapArgs>();
  CLI::App* sub = app.add_subcommand("capmap", "capability maps of a robot's arms: build, query, info");
  sub->require_subcommand(1);

  CLI::App* build = sub->add_subcommand("build", "build an arm's capability map by numerical IK (KDL)");
  build->add_option("--robot", args->robot, "robot file (robots/*.yaml)")->required();
  build->add_option("--arm", args->arm, "right or left")->capture_default_str();
  build->add_option("--out", args->out, "map file to write (*.capmap; '-' for stdout)")->required();
  build->add_option("--voxel", args->voxel, "voxel edge [m]")->capture_default_str();
  build->add_option("--directions", args->directions, "approach directions per voxel")->capture_default_str();
  build->add_option("--rolls", args->rolls, "gripper rolls per direction (1 for a roll-free wrist)")->capture_default_str();
  build->add_option("--jobs", args->jobs, "worker threads, in [1, 1024]")->capture_default_str();
  build->add_option("--seed", args->seed, "seed of the IK restarts, in [0, 2^64)")
      ->check(seedCheck())
      ->capture_default_str();
  build->add_option("--restarts", args->restarts, "random IK starts per sample after the warm start, 0..100")->capture_default_str();
  build->add_flag("--quiet", args->quiet, "no progress on stderr");
  build->add_option("--json", args->json, "write the build summary as JSON ('-' for stdout)");

  CLI::App* query = sub->add_subcommand("query", "is a tool pose reachable (from a base pose)?");
  query->add_option("--map", args->map, "map file")->required();
  query->add_option("--tool", args->tool, "tool point X,Y,Z [m] (base frame, or the frame of --base)")->required();
  query->add_option("--approach", args->approach, "approach direction AX,AY,AZ (tool z)")->required();
  query->add_option("--roll", args->roll, "gripper roll about the approach [rad]")->capture_default_str();
  query->add_option("--base", args->base, "base pose DX,DY,YAW in the tool's frame (m, m, rad); default 0,0,0");
  query->add_option("--robot", args->robot, "robot file: check that the map was built for it");
  query->add_option("--json", args->json, "write the answer as JSON ('-' for stdout)");

  CLI::App* info = sub->add_subcommand("info", "print a map file's header");
  info->add_option("--map", args->map, "map file")->required();
  info->add_option("--json", args->json, "write the header as JSON ('-' for stdout)");

  return [args, build, query, info]() -> int {
    if (build->parsed()) return runBuild(*args);
    if (query->parsed()) return runQuery(*args);
    if (info->parsed()) return runInfo(*args);
    return 2;
  };
}

namespace {
const CommandRegistration capmapRegistration{"capmap", addCapmapCommand};
}  // namespace

}  // namespace arplace::cli
