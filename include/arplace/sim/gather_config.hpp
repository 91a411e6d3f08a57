#pragma once
/// @file gather_config_yaml.hpp
/// Gather configurations (`configs/gather_*.yaml`, docs/design.md §6, docs/gathering.md): the robot
/// file, grasp, arm, object, seed, the design of object poses and base positions in the relative
/// feature space, the exploration strategy, the episode runner and the prefilters. Strict: unknown
/// or duplicate fields, wrong types, non-finite numbers and inconsistent values are errors whose
/// message names the file, the dotted field path, the value and its line and column.

#include "arplace/sim/gather.hpp"
#include "arplace/sim/runner_config.hpp"

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace arplace::io {

/// One prefilter of the configuration, in the order given (the first that labels a request wins).
struct PrefilterSpec {
  std::string name;              ///< "table_distance" or "capability_map"
  /// table_distance: the base radius [m]; nullopt: the robot file's base radius.
  std::optional<double> radius;
  double margin = 0.0;           ///< table_distance: extra clearance [m]
  /// capability_map: map files (resolved against the config's directory), at most one per arm.
  std::vector<std::filesystem::path> maps;
  int neighbourDirections = 3;   ///< capability_map: directions tried around the approach
};

/// A gather configuration; its episode runner (`runner`, `mujoco`, `analytic`) is the
/// RunnerConfig it derives from (sim/runner_config.hpp, makeRunnerFactory).
struct GatherConfig : RunnerConfig {
  std::filesystem::path robot;   ///< robot file, resolved against the config's directory
  GatherPlan plan;
  std::vector<PrefilterSpec> prefilters;
};

/// The object a grasp uses when the configuration names none: side -> cup, top -> glass.
/// nullopt for other grasps.
std::optional<std::string> defaultObjectForGrasp(std::string_view grasp);

/// Parses a configuration; relative paths are resolved against `baseDir`.
/// @throws arplace::InvalidInput naming source, field and problem
GatherConfig parseGatherConfig(std::string_view yaml, std::string_view source, const std::filesystem::path& baseDir);
/// Reads and parses a file (paths relative to its directory).
GatherConfig loadGatherConfig(const std::filesystem::path& path);

/// The configuration's prefilters, in its order, once the robot is checked to have the arm the
/// config gathers (InvalidInput naming the robot file, field "arms"): table_distance with the robot's base radius unless
/// the config gives one; capability_map with its map files, each checked against the robot
/// (requireCompatible), at most one per arm and one for the plan's arm. `configPath` names the
/// config in errors (`arplace gather` and the Python module's gather).
/// @throws ModelError for a map file of an arm the robot lacks or an incompatible map,
///         InvalidInput (field prefilters[i].capability_map...) for two maps of one arm or none for
///         the plan's arm, and as loadCapabilityMap
std::vector<std::unique_ptr<Prefilter>> makePrefilters(const GatherConfig& config, const RobotDescription& robot,
                                                     const std::filesystem::path& configPath);

}  // namespace arplace::io
