#include "commands.hpp"

#include "arplace/error.hpp"
#include "arplace/io/catalog_yaml.hpp"
#include "arplace/io/grid_json.hpp"
#include "arplace/io/result_json.hpp"
#include "arplace/io/scene_yaml.hpp"
#include "arplace/place/diagnosis.hpp"
#include "arplace/place/query.hpp"
#include "arplace/render/png.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

namespace arplace::cli {
namespace {

struct QueryArgs {
  std::string scene;
  std::string object;
  std::string png;
  std::string json;
  std::string grid;
  std::string layers;
};

int runQuery(const QueryArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const Scene scene = io::loadScene(args.scene);
  const ModelCatalog catalog = io::loadCatalog(io::modelsDirectory(scene, args.scene));

  const SceneObject* object = nullptr;
  if (!args.object.empty()) {
    object = scene.findObject(args.object);
    if (object == nullptr) throw InvalidInput(args.scene, "objects", "no object named '" + args.object + "'");
  } else if (scene.objects.size() == 1) {
    object = &scene.objects.front();
  } else {
    std::string names;
    for (const SceneObject& o : scene.objects) names += (names.empty() ? "" : ", ") + o.name;
    throw InvalidInput(args.scene, "objects", "--object NAME is required, the scene has: " + names);
  }

  const GridGeometry world = sceneGridGeometry(scene, 1.2);
  QueryOptions options;
  options.keepLayers = !args.layers.empty();
  const ObjectArplace arplace = computeObjectArplace(scene, catalog, *object, world, options);

  QueryReport report;
  report.object = object->name;
  report.best = bestPlace(arplace);
  report.pMax = report.best.p;
  report.grid = world;
  report.edgesComputed = arplace.edgesComputed;
  report.timingMs = arplace.timingMs;
  if (scene.task.wTime == 0.0 && scene.task.wEnergy == 0.0) {
    report.utility = report.best.p * scene.task.wSuccess;
  } else {
    report.utilityNote = "travel time and energy are not implemented yet (issue 6): best is by probability";
    std::cerr << "arplace: warning: " << report.utilityNote << '\n';
  }
  const auto diagnosisStart = std::chrono::steady_clock::now();
  report.diagnosis = diagnose(scene, catalog, *object, world, report.pMax).verdict;
  report.timingMs["diagnosis"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - diagnosisStart).count();

  if (!args.grid.empty()) io::saveGrid(arplace.probability, args.grid);
  if (!args.png.empty()) {
    render::Overlay overlay;
    overlay.scene = &scene;
    overlay.robotRadius = catalog.robotRadius;
    if (report.best.found) overlay.best = Vector2(report.best.x, report.best.y);
    overlay.title = "ARPlace for " + object->name;
    render::writeGridPng(arplace.probability, args.png, render::ColorScale::Probability, overlay);
  }
  if (!args.layers.empty()) {
    for (const Layer& layer : arplace.layers) {
      render::Overlay overlay;
      overlay.scene = &scene;
      overlay.robotRadius = catalog.robotRadius;
      overlay.title = object->name + ": " + layer.name;
      render::writeGridPng(layer.grid, std::filesystem::path(args.layers) / (layer.name + ".png"),
                           render::ColorScale::Probability, overlay);
    }
  }
  report.timingMs["total_command"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!args.json.empty()) io::saveQueryReport(report, args.json);

  if (args.json != "-") {
    std::printf("object %s: ", report.object.c_str());
    if (report.best.found)
      std::printf("best place x=%.3f y=%.3f yaw=%.4f p=%.3f (%s arm, %s grasp, table %s edge %d, type %s)\n",
                  report.best.x, report.best.y, report.best.yaw, report.best.p,
                  std::string(toString(report.best.source.arm)).c_str(), report.best.source.grasp.c_str(),
                  report.best.source.table.c_str(), report.best.source.edge, report.best.source.type.c_str());
    else
      std::printf("no place with a grasp success probability above 0\n");
    std::printf("p_max %.3f, diagnosis %s, ARPlace computed in %.2f ms (%d edge problems)\n", report.pMax,
                report.diagnosis.c_str(), arplace.timingMs.at("overall"), arplace.edgesComputed);
  }
  return 0;
}

}  // namespace

Runner addQueryCommand(CLI::App& app) {
  auto args = std::make_shared<QueryArgs>();
  CLI::App* sub = app.add_subcommand("query", "ARPlace for one object: best place, p*, arm, edge, grasp, diagnosis");
  sub->add_option("scene", args->scene, "scene file (*.scene.yaml)")->required();
  sub->add_option("--object", args->object, "object name (required when the scene has several)");
  sub->add_option("--png", args->png, "write the probability grid as a PNG picture");
  sub->add_option("--json", args->json, "write the result as JSON ('-' for stdout)");
  sub->add_option("--grid", args->grid, "write the final grid as JSON (OccupancyGrid layout with floats)");
  sub->add_option("--layers", args->layers, "directory for a PNG of every intermediate grid (must exist)");
  return [args] { return runQuery(*args); };
}

const CommandRegistration registration{"query", addQueryCommand};

}  // namespace arplace::cli
