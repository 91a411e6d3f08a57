#include "arplace/io/catalog_yaml.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/gsm_json.hpp"
#include "arplace/io/strict_yaml.hpp"
#include "arplace/utility/passability.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace arplace::io {
namespace {

using namespace yaml;

ModelCatalog parseCatalogRoot(const Reader& r, const YAML::Node& root,
                       std::map<std::string, std::map<Arm, std::string>>& files) {
  if (!root.IsMap()) r.fail("", "expected a map with robot_radius, types and grasps, got " + describe(root), root);
  const MapView top(r, root, "", {"version", "robot_radius", "types", "grasps"});
  ModelCatalog catalog;
  if (auto v = top.get("version")) r.version(*v);

  const YAML::Node radius = top.require("robot_radius");
  catalog.robotRadius = r.number(radius, "robot_radius");
  if (!(catalog.robotRadius > 0.0 && catalog.robotRadius <= kMaxRobotRadius))
    r.fail("robot_radius", "must be in (0, " + formatNumber(kMaxRobotRadius) + "] m, got " + formatNumber(catalog.robotRadius),
           radius);

  const YAML::Node grasps = top.require("grasps");
  const auto graspEntries = r.namedEntries(grasps, "grasps");
  if (graspEntries.empty()) r.fail("grasps", "must name at least one grasp", grasps);
  for (const auto& [grasp, value] : graspEntries) {
    const std::string gp = join("grasps", grasp);
    const MapView arms(r, value, gp, {"right", "left"});
    if (arms.size() == 0) r.fail(gp, "needs a model file for right or left (or both)", value);
    auto& perArm = files[grasp];
    for (std::size_t i = 0; i < arms.size(); ++i) {
      const auto& [armName, file] = arms.entry(i);
      perArm[*armFromString(armName)] = r.filePath(file, join(gp, armName));
    }
  }

  const YAML::Node types = top.require("types");
  const auto typeEntries = r.namedEntries(types, "types");
  if (typeEntries.empty()) r.fail("types", "must name at least one object type", types);
  std::string known;
  for (const auto& g : graspEntries) known += (known.empty() ? "" : ", ") + g.first;
  for (const auto& [type, value] : typeEntries) {
    const std::string tp = join("types", type);
    if (!value.IsSequence()) r.fail(tp, "expected a sequence of grasp names, got " + describe(value), value);
    if (value.size() == 0) r.fail(tp, "must name at least one grasp", value);
    std::vector<std::string>& list = catalog.typeGrasps[type];
    std::size_t i = 0;
    for (const YAML::Node& g : value) {
      const std::string gp = at(tp, i++);
      std::string grasp = r.name(g, gp);
      const auto isGrasp = [&](const auto& e) { return e.first == grasp; };
      if (std::none_of(graspEntries.begin(), graspEntries.end(), isGrasp)) r.fail(gp, "unknown grasp '" + grasp + "' (grasps: " + known + ")", g);
      if (std::find(list.begin(), list.end(), grasp) != list.end()) r.fail(gp, "duplicate grasp '" + grasp + "'", g);
      list.push_back(std::move(grasp));
    }
  }
  return catalog;
}

}  // namespace

ModelCatalog parseCatalog(std::string_view yaml, std::string_view source,
                          std::map<std::string, std::map<Arm, std::string>>* modelFiles) {
  std::map<std::string, std::map<Arm, std::string>> files;
  ModelCatalog catalog = parseDocument(yaml, source, "robot_radius, types and grasps",
                                       [&](const Reader& r, const YAML::Node& root) { return parseCatalogRoot(r, root, files); });
  if (modelFiles) *modelFiles = std::move(files);
  catalog.source = std::string(source);
  return catalog;
}

ModelCatalog buildCatalog(std::string_view yaml, std::string_view source, const CatalogModelSource& modelFor) {
  std::map<std::string, std::map<Arm, std::string>> files;
  ModelCatalog catalog = parseCatalog(yaml, source, &files);
  const std::string listing(source);
  for (const auto& [grasp, arms] : files) {
    for (const auto& [arm, name] : arms) {
      auto [model, where] = modelFor(grasp, arm, name);
      if (model.grasp != grasp)
        throw ModelError(where, "grasp", "is '" + model.grasp + "' but " + listing + " lists it for grasp '" + grasp + "'");
      if (model.arm != arm)
        throw ModelError(where, "arm",
                         "is '" + std::string(toString(model.arm)) + "' but " + listing + " lists it for arm '" +
                             std::string(toString(arm)) + "' of grasp '" + grasp + "'");
      catalog.models[grasp].emplace(arm, std::move(model));
    }
  }
  return catalog;
}

ModelCatalog loadCatalog(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / "catalog.yaml";
  return buildCatalog(readFile(file), file.string(), [&](const std::string&, Arm, const std::string& name) {
    const std::filesystem::path path = dir / name;
    return std::pair<GeneralizedSuccessModel, std::string>(loadModel(path), path.string());
  });
}

}  // namespace arplace::io
