#include "arplace/sim/gather_config.hpp"

#include "arplace/base/error.hpp"
#include "arplace/experience/experience.hpp"
#include "arplace/geometry/polygon.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/robot_yaml.hpp"
#include "arplace/io/strict_yaml.hpp"
#include "arplace/sim/capability_map.hpp"
#include "arplace/sim/capability_map_file.hpp"
#include "arplace/sim/table_prefilter.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <memory>
#include <cmath>
#include <utility>

namespace arplace::io {
namespace {

// Limits (docs/gathering.md §3): ringIndex measures each base position's distance to the region
// (linear in its vertices), once per design base position and object pose; a human-biased group
// holds the rings of its poses' base positions (sim/gather.hpp).
constexpr std::size_t kMaxRegionVertices = 1000;
constexpr std::uint64_t kMaxHumanBiasedBases = 1000000;

// The strict reading of strict_yaml.hpp, shared with the scene, robot and catalog files.
using namespace yaml;

// A range [first, last, step] or a single number (one value).
DesignRange parseRange(const Reader& r, const YAML::Node& n, const std::string& path, bool angle) {
  DesignRange range;
  if (n.IsScalar()) {
    range.first = range.last = r.number(n, path);
    range.step = 1.0;
    return range;
  }
  const auto s = r.sequence(n, path, 3, "[first, last, step]");
  range.first = r.number(s[0], at(path, 0));
  range.last = r.number(s[1], at(path, 1));
  range.step = r.number(s[2], at(path, 2));
  if (!(range.step > 0.0)) r.fail(at(path, 2), "step must be > 0, got " + describe(s[2]), s[2]);
  if (range.last < range.first)
    r.fail(path, "last " + formatNumber(range.last) + " must be >= first " + formatNumber(range.first), n);
  const double count = std::floor((range.last - range.first) / range.step + 1e-6) + 1.0;
  if (count > 100000.0) r.fail(path, "more than 100000 values (" + formatNumber(count) + ")", n);
  if (angle && range.last - range.first >= 2.0 * kPi + 1e-9)
    r.fail(path, "an angle range must span less than 2 pi rad (values are normalised to (-pi, pi])", n);
  return range;
}

GatherDesign parseDesign(const Reader& r, const YAML::Node& n) {
  const MapView m(r, n, "design", {"obj_dx", "obj_dpsi", "rob_dx", "rob_dy", "rob_dpsi"});
  GatherDesign d;
  d.objDx = parseRange(r, m.require("obj_dx"), m.path("obj_dx"), false);
  if (auto v = m.get("obj_dpsi")) {
    d.objDpsi = parseRange(r, *v, m.path("obj_dpsi"), true);
  } else {
    d.objDpsi = {0.0, 0.0, 1.0};
  }
  d.robDx = parseRange(r, m.require("rob_dx"), m.path("rob_dx"), false);
  d.robDy = parseRange(r, m.require("rob_dy"), m.path("rob_dy"), false);
  if (auto v = m.get("rob_dpsi")) d.robDpsi = r.number(*v, m.path("rob_dpsi"));
  const double poses = static_cast<double>(rangeValues(d.objDx, false).size() * rangeValues(d.objDpsi, true).size());
  const double bases = static_cast<double>(rangeValues(d.robDx, false).size() * rangeValues(d.robDy, false).size());
  // Gathering holds the stored rows of its grasp and arm, which a read returns up to kMaxExperienceRows.
  if (poses * bases > static_cast<double>(kMaxExperienceRows))
    r.fail("design",
           "more than " + std::to_string(kMaxExperienceRows) + " episodes (" + formatNumber(poses * bases) + ")", n);
  return d;
}

HumanBiasedStrategy parseHumanBiased(const Reader& r, const YAML::Node& n, const std::string& path) {
  const MapView m(r, n, path, {"region", "centre", "center", "radius", "ring", "follow_object", "samples_per_ring"});
  HumanBiasedStrategy hb;
  const bool hasRegion = m.get("region").has_value();
  const bool hasCentre = m.get("centre").has_value() || m.get("center").has_value();
  if (hasRegion == hasCentre)
    r.fail(path, "give either region: [[dx, dy], ...] or centre: [dx, dy] with radius: r", n);
  if (m.get("centre") && m.get("center")) r.fail(m.path("center"), "give centre or center, not both", n);
  if (hasRegion) {
    if (m.get("radius")) r.fail(m.path("radius"), "radius goes with centre, not with region", n);
    const std::string p = m.path("region");
    const auto s = r.sequence(*m.get("region"), p);
    if (s.size() < 3) r.fail(p, "a region needs at least 3 vertices, got " + std::to_string(s.size()), *m.get("region"));
    if (s.size() > kMaxRegionVertices)
      r.fail(p, "a region has at most " + std::to_string(kMaxRegionVertices) + " vertices, got " + std::to_string(s.size()),
             *m.get("region"));
    for (std::size_t i = 0; i < s.size(); ++i) hb.region.push_back(r.point(s[i], at(p, i), "[dx, dy]"));
    if (!isSimplePolygon(hb.region)) r.fail(p, "not a simple polygon (edges cross or touch)", *m.get("region"));
    if (signedArea(hb.region) < 0.0) std::reverse(hb.region.begin(), hb.region.end());
  } else {
    const char* key = m.get("centre") ? "centre" : "center";
    const Vector2 c = r.point(*m.get(key), m.path(key), "[dx, dy]");
    const double radius = r.positive(m.require("radius"), m.path("radius"));
    for (const Vector2& v : regularPolygon(radius, 32)) hb.region.push_back(c + v);
  }
  if (auto v = m.get("ring")) hb.ring = r.positive(*v, m.path("ring"));
  if (auto v = m.get("follow_object")) hb.followObject = r.boolean(*v, m.path("follow_object"));
  if (auto v = m.get("samples_per_ring"))
    hb.samplesPerRing = static_cast<int>(r.integer(*v, m.path("samples_per_ring"), 0, 1000000));
  return hb;
}

void parseStrategy(const Reader& r, const YAML::Node& n, GatherPlan& plan) {
  if (n.IsScalar()) {
    if (n.Scalar() == "grid") {
      plan.strategy = GatherStrategy::Grid;
      return;
    }
    if (n.Scalar() == "human_biased")
      r.fail("strategy", "human_biased needs parameters: strategy: {human_biased: {region: ..., ring: 0.05}}", n);
    r.fail("strategy", "unknown strategy " + describe(n) + " (expected grid or human_biased)", n);
  }
  const MapView m(r, n, "strategy", {"grid", "human_biased"});
  if (m.size() != 1) r.fail("strategy", "give exactly one strategy (grid or human_biased)", n);
  if (m.entry(0).first == "grid") {
    if (!m.entry(0).second.IsNull()) MapView(r, m.entry(0).second, "strategy.grid", {});
    plan.strategy = GatherStrategy::Grid;
    return;
  }
  plan.strategy = GatherStrategy::HumanBiased;
  plan.humanBiased = parseHumanBiased(r, m.require("human_biased"), "strategy.human_biased");
  const std::uint64_t bases = DesignGrid(plan).baseCount();
  if (bases > kMaxHumanBiasedBases)
    r.fail("strategy.human_biased", "explores at most 10^6 base positions per object pose, the design has " +
                                        std::to_string(bases) + " (rob_dx x rob_dy)", n);
}

PrefilterSpec parsePrefilter(const Reader& r, const YAML::Node& n, const std::string& path,
                             const std::filesystem::path& baseDir) {
  PrefilterSpec spec;
  YAML::Node params;
  if (n.IsScalar()) {
    spec.name = n.Scalar();
  } else {
    const MapView m(r, n, path, {"table_distance", "capability_map"});
    if (m.size() != 1) r.fail(path, "give exactly one prefilter per entry", n);
    spec.name = m.entry(0).first;
    params = m.entry(0).second;
  }
  if (spec.name == "table_distance") {
    if (params && !params.IsNull()) {
      const MapView m(r, params, path + ".table_distance", {"radius", "margin"});
      if (auto v = m.get("radius")) spec.radius = r.positive(*v, m.path("radius"));
      if (auto v = m.get("margin")) spec.margin = r.number(*v, m.path("margin"));
    }
  } else if (spec.name == "capability_map") {
    const std::string p = path + ".capability_map";
    if (!params || params.IsNull()) r.fail(p, "needs the map file: {capability_map: {file: right.capmap}}", n);
    const MapView m(r, params, p, {"file", "files", "neighbour_directions"});
    if (m.get("file") && m.get("files")) r.fail(p, "give file or files, not both", params);
    if (auto v = m.get("file")) spec.maps.push_back(baseDir / r.filePath(*v, m.path("file")));
    if (auto v = m.get("files")) {
      const auto s = r.sequence(*v, m.path("files"));
      if (s.empty() || s.size() > 2) r.fail(m.path("files"), "list one or two map files (one per arm)", *v);
      for (std::size_t i = 0; i < s.size(); ++i) spec.maps.push_back(baseDir / r.filePath(s[i], at(m.path("files"), i)));
    }
    if (spec.maps.empty()) r.fail(p + ".file", "missing field", params);
    if (auto v = m.get("neighbour_directions"))
      spec.neighbourDirections = static_cast<int>(r.integer(*v, m.path("neighbour_directions"), 1, 64));
  } else {
    r.fail(path, "unknown prefilter " + quoteForMessage(spec.name) + " (expected table_distance or capability_map)", n);
  }
  return spec;
}

bool isName(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
          c == '.'))
      return false;
  return true;
}

// The grasp each shipped object is grasped with (sim/objects.hpp, dissertation 3.6.1).
std::optional<std::string> graspOfObject(const std::string& object) {
  if (object == "cup" || object == "plate") return "side";
  if (object == "glass" || object == "knife") return "top";
  return std::nullopt;
}

GatherConfig parseRoot(const Reader& r, const YAML::Node& root, const std::filesystem::path& baseDir) {
  const MapView m(r, root, "",
                  {"version", "robot", "grasp", "arm", "object", "seed", "design", "strategy", "runner", "prefilters"});
  GatherConfig config;
  if (auto v = m.get("version")) r.version(*v);
  config.robot = baseDir / r.filePath(m.require("robot"), "robot");
  {
    const YAML::Node v = m.require("grasp");
    config.plan.grasp = r.name(v, "grasp");
    if (!isName(config.plan.grasp)) r.fail("grasp", "not a name of letters, digits, '_', '-', '.': " + describe(v), v);
  }
  {
    const YAML::Node v = m.require("arm");
    const std::optional<Arm> arm = armFromString(r.name(v, "arm"));
    if (!arm) r.fail("arm", "unknown arm " + describe(v) + " (expected right or left)", v);
    config.plan.arm = *arm;
  }
  if (auto v = m.get("object")) {
    config.plan.object = r.name(*v, "object");
    const auto grasp = graspOfObject(config.plan.object);
    if (!grasp) r.fail("object", "unknown object " + describe(*v) + " (expected cup, glass, plate or knife)", *v);
    if (*grasp != config.plan.grasp)
      r.fail("object", "the " + config.plan.object + " is grasped with the " + *grasp + " grasp, not " +
                           quoteForMessage(config.plan.grasp),
             *v);
  } else {
    const auto object = defaultObjectForGrasp(config.plan.grasp);
    if (!object)
      r.fail("object", "missing field (no default object for grasp " + quoteForMessage(config.plan.grasp) + ")", root);
    config.plan.object = *object;
  }
  config.plan.seed = r.unsignedInteger(m.require("seed"), "seed");
  config.plan.design = parseDesign(r, m.require("design"));
  if (auto v = m.get("strategy")) parseStrategy(r, *v, config.plan);
  if (auto v = m.get("runner")) parseRunnerConfig(r, *v, "runner", config);
  if (config.runner == RunnerKind::Analytic && config.plan.grasp != "side" && config.plan.grasp != "top")
    r.fail("runner", "the analytic runner knows the grasps side and top, not " + quoteForMessage(config.plan.grasp),
           *m.get("runner"));
  if (auto v = m.get("prefilters")) {
    const auto s = r.sequence(*v, "prefilters");
    for (std::size_t i = 0; i < s.size(); ++i) {
      PrefilterSpec spec = parsePrefilter(r, s[i], at("prefilters", i), baseDir);
      for (const PrefilterSpec& other : config.prefilters)
        if (other.name == spec.name) r.fail(at("prefilters", i), "duplicate prefilter " + quoteForMessage(spec.name), s[i]);
      config.prefilters.push_back(std::move(spec));
    }
  }
  return config;
}

}  // namespace

std::optional<std::string> defaultObjectForGrasp(std::string_view grasp) {
  if (grasp == "side") return "cup";
  if (grasp == "top") return "glass";
  return std::nullopt;
}

GatherConfig parseGatherConfig(std::string_view yaml, std::string_view source, const std::filesystem::path& baseDir) {
  return parseDocument(yaml, source, "a map of gather fields", [&](const Reader& r, const YAML::Node& root) {
    if (!root.IsMap()) r.fail("", "expected a map of gather fields at the top level, got " + describe(root), root);
    return parseRoot(r, root, baseDir);
  });
}

GatherConfig loadGatherConfig(const std::filesystem::path& path) {
  return parseGatherConfig(readFile(path), path.string(), path.parent_path());
}

std::vector<std::unique_ptr<Prefilter>> makePrefilters(const GatherConfig& config, const RobotDescription& robot,
                                                     const std::filesystem::path& configPath) {
  const std::string source = configPath.string();
  requireArm(robot, config.plan.arm, config.robot.string());
  std::vector<std::unique_ptr<Prefilter>> owned;
  for (std::size_t i = 0; i < config.prefilters.size(); ++i) {
    const io::PrefilterSpec& spec = config.prefilters[i];
    if (spec.name == "table_distance") {
      owned.push_back(std::make_unique<TableDistancePrefilter>(spec.radius.value_or(robot.baseRadius), spec.margin));
    } else {
      // capability_map: one map per arm, checked against the robot file's arm.
      std::vector<CapabilityMap> maps;
      for (const std::filesystem::path& file : spec.maps) {
        CapabilityMap map = io::loadCapabilityMap(file);
        const ArmDescription* arm = robot.arm(map.header().side);
        if (arm == nullptr)
          throw ModelError(file.string(), "arm", "the robot " + config.robot.string() + " has no " +
                                                     std::string(toString(map.header().side)) + " arm");
        requireCompatible(map, robot, *arm, file.string());
        for (const CapabilityMap& other : maps)
          if (other.header().side == map.header().side)
            throw InvalidInput(source, "prefilters[" + std::to_string(i) + "].capability_map.files",
                               "two maps for the " + std::string(toString(map.header().side)) + " arm");
        maps.push_back(std::move(map));
      }
      // The prefilter labels only requests of an arm it has a map for: without the plan's arm it
      // would silently label nothing.
      const bool forPlanArm = std::any_of(maps.begin(), maps.end(), [&](const CapabilityMap& m) {
        return m.header().side == config.plan.arm;
      });
      if (!forPlanArm)
        throw InvalidInput(source, "prefilters[" + std::to_string(i) + "].capability_map",
                           "no map for the " + std::string(toString(config.plan.arm)) +
                               " arm, the arm this config gathers (the map files are for the " +
                               std::string(toString(maps.front().header().side)) + " arm)");
      const double tableHeight = config.mujoco.tableHeight;
      owned.push_back(std::make_unique<CapabilityMapPrefilter>(
          std::move(maps), [tableHeight](const EpisodeRequest& r) { return requestGraspPose(r, tableHeight); },
          spec.neighbourDirections));
    }
  }
  return owned;
}

}  // namespace arplace::io
