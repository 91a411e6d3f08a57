#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/ros_map.hpp"
#include "arplace/io/catalog_yaml.hpp"
#include "arplace/io/grid_json.hpp"
#include "arplace/io/result_json.hpp"
#include "arplace/io/scene_yaml.hpp"
#include "arplace/pipeline/report.hpp"
#include "arplace/render/png.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

namespace arplace::cli {
namespace {

struct QueryArgs {
  std::string scene;
  std::string object;
  std::string objects;
  std::string png;
  std::string json;
  std::string grid;
  std::string layers;
  std::string rosMap;
  double repellerRadius = 0.25;
  bool noDiagnosis = false;
  bool plans = false;
};

std::vector<std::string> splitNames(const std::string& list) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = list.find(',', start);
    std::string name = list.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    while (!name.empty() && name.front() == ' ') name.erase(name.begin());
    while (!name.empty() && name.back() == ' ') name.pop_back();
    names.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return names;
}

// The objects the query is about, checked against the scene.
std::vector<std::string> queriedObjects(const QueryArgs& args, const Scene& scene) {
  if (!args.object.empty() && !args.objects.empty())
    throw InvalidInput("arplace query", "--object/--objects", "give one of them, not both");
  std::vector<std::string> names;
  if (!args.objects.empty()) {
    names = splitNames(args.objects);
    if (names.size() != 2 || names[0].empty() || names[1].empty())
      throw InvalidInput("arplace query", "--objects", "expected two names A,B, got '" + args.objects + "'");
    if (names[0] == names[1])
      throw InvalidInput("arplace query", "--objects", "the two objects must differ ('" + args.objects + "')");
  } else if (!args.object.empty()) {
    names = {args.object};
  } else if (scene.objects.size() == 1) {
    names = {scene.objects.front().name};
  } else {
    std::string list;
    for (const SceneObject& o : scene.objects) list += (list.empty() ? "" : ", ") + o.name;
    throw InvalidInput(args.scene, "objects", "--object NAME is required, the scene has: " + list);
  }
  for (const std::string& n : names)
    if (scene.findObject(n) == nullptr) throw InvalidInput(args.scene, "objects", "no object named '" + n + "'");
  return names;
}

// <dir>/<stem>_utility<ext> beside the probability picture <dir>/<stem><ext>.
// The file beside `path` whose stem has `suffix` appended: out.png -> out_utility.png.
std::filesystem::path suffixedPath(const std::filesystem::path& path, const std::string& suffix,
                                   const std::string& defaultExtension) {
  const std::string ext = path.has_extension() ? path.extension().string() : defaultExtension;
  return path.parent_path() / (path.stem().string() + suffix + ext);
}

std::filesystem::path utilityPngPath(const std::filesystem::path& png) { return suffixedPath(png, "_utility", ".png"); }

std::string seconds(double t) {
  if (!std::isfinite(t)) return "inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", t);
  return buf;
}

void printChoice(const char* label, const PlaceChoice& c) {
  if (!c.found) {
    std::printf("%s: none\n", label);
    return;
  }
  std::printf("%s: x=%.3f y=%.3f yaw=%.4f p=%.3f utility %s, travel %s", label, c.x, c.y, c.yaw, c.p,
              std::isfinite(c.utility) ? seconds(c.utility).c_str() : "-inf", seconds(c.seconds).c_str());
  if (std::isfinite(c.joules)) std::printf(", energy %.0f J", c.joules);
  std::printf("\n");
}

// The table of Fig. 7.15: per plan p(obj1), p(obj2), t(plan), u(plan).
void printPlans(const TwoObjectPlans& plans) {
  std::printf("plans (%s, %s): t = drives + manipulations, u = (p1 + p2) * w_S - w_T * t\n", plans.objects[0].c_str(),
              plans.objects[1].c_str());
  std::printf("  plan  p(%s)  p(%s)  arms   t(plan)   u(plan)  steps\n", plans.objects[0].c_str(),
              plans.objects[1].c_str());
  for (const PlanEvaluation& e : plans.plans) {
    const std::string kind(toString(e.kind));
    if (!e.feasible) {
      std::printf("  %s)    -      -      -        -         -      %s (%s)\n", kind.c_str(),
                  describePlan(e.kind, plans.objects[0], plans.objects[1]).c_str(), e.note.c_str());
      continue;
    }
    const std::string arms = std::string(1, toString(e.arm[0])[0] == 'r' ? 'R' : 'L') +
                             std::string(1, toString(e.arm[1])[0] == 'r' ? 'R' : 'L');
    std::printf("  %s)   %.3f  %.3f  %s  %7.1f s  %7.1f s  %s\n", kind.c_str(), e.p[0], e.p[1], arms.c_str(), e.seconds,
                e.utility, describePlan(e.kind, plans.objects[0], plans.objects[1]).c_str());
  }
  const auto name = [](const std::optional<PlanKind>& k) { return k ? std::string(toString(*k)) : std::string("none"); };
  std::printf("best plan by utility: %s; by the two-object threshold rule (p12 %.3f vs %.2f): %s\n",
              name(plans.best).c_str(), plans.twoObjectP, plans.threshold, name(plans.byThreshold).c_str());
  std::printf("plans evaluated in %.2f ms (%d travel-time runs besides the robot's)\n", plans.ms, plans.dijkstraRuns);
}

render::Overlay overlayFor(const Scene& scene, const ModelCatalog& catalog, const std::string& title,
                           double repellerRadius) {
  render::Overlay overlay;
  overlay.scene = &scene;
  overlay.robotRadius = catalog.robotRadius;
  overlay.title = title;
  // Each failure (repeller, 5.8) as the circle where its repeller reaches 1.
  for (const Vector2& f : scene.failures) {
    std::vector<Vector2> circle;
    for (int k = 0; k < 48; ++k) {
      const double a = 2.0 * kPi * k / 48;
      circle.emplace_back(f.x() + repellerRadius * std::cos(a), f.y() + repellerRadius * std::sin(a));
    }
    overlay.polygons.push_back(std::move(circle));
  }
  return overlay;
}

int runQuery(const QueryArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  requireInRange("--repeller-radius", args.repellerRadius, kMinRepellerRadius, kMaxRepellerRadius, "m");
  const bool toStdout = checkOutputOptions({{"--json", args.json}, {"--png", args.png}, {"--grid", args.grid}},
                                        {{"--layers", args.layers}});
  if (args.rosMap == io::kStdoutPath)
    throw InvalidInput("", "--ros-map", "writes two files (OUT.yaml and OUT.pgm), it cannot be '-' (stdout)");
  const Scene scene = io::loadScene(args.scene);
  const ModelCatalog catalog = io::loadCatalog(io::modelsDirectory(scene, args.scene));
  const std::vector<std::string> names = queriedObjects(args, scene);
  if (args.plans && names.size() != 2)
    throw InvalidInput("arplace query", "--plans", "plans need two objects: give --objects A,B");
  if (args.plans && !scene.putDown)
    throw InvalidInput(args.scene, "put_down", "--plans needs a put-down pose (put_down: [x, y, yaw]), the scene has none");

  const GridGeometry world = sceneGridGeometry(scene);
  if (args.plans && !world.cellOf(scene.putDown->translation())) {
    const Vector2 hi = world.upperCorner();
    char box[160];
    std::snprintf(box, sizeof box, "(%.3f, %.3f) is outside the grid [%.3f, %.3f] x [%.3f, %.3f]; widen grid.bounds",
                  scene.putDown->x, scene.putDown->y, world.origin.x(), hi.x(), world.origin.y(), hi.y());
    throw InvalidInput(args.scene, "put_down", box);
  }
  AnswerOptions options;
  options.keepLayers = !args.layers.empty();
  options.diagnose = !args.noDiagnosis;
  options.repellerOptions.radius = args.repellerRadius;
  options.plans = args.plans;
  // The utility picture and the utility and travel-time maps show every cell.
  options.completeTravel = !args.png.empty() || !args.rosMap.empty() || !args.layers.empty();
  QueryAnswer answer = answerQuery(scene, catalog, names, world, options);
  QueryReport& report = answer.report;
  if (!report.utilityNote.empty()) std::cerr << "arplace: warning: " << report.utilityNote << '\n';

  const std::string what = names.size() == 2 ? names[0] + " and " + names[1] : names[0];
  if (!args.grid.empty()) io::saveGrid(answer.probability, args.grid);
  if (!args.png.empty()) {
    render::Overlay overlay = overlayFor(scene, catalog, "ARPlace for " + what, args.repellerRadius);
    if (!report.scheme.empty()) overlay.title += " (" + report.scheme + ")";
    if (report.best.found) overlay.best = Vector2(report.best.x, report.best.y);
    render::writeGridPng(answer.probability, args.png, render::ColorScale::Probability, overlay);
    // The utility-based ARPlace beside it (blue scale, -inf black): <stem>_utility.png; not
    // beside stdout.
    if (!answer.utility.data().empty() && args.png != io::kStdoutPath) {
      render::Overlay u = overlay;
      u.title = "Utility for " + what + (report.scheme.empty() ? "" : " (" + report.scheme + ")") + " [s]";
      if (report.utility) {
        char buf[64];
        std::snprintf(buf, sizeof buf, ", u* = %.1f s", *report.utility);
        u.title += buf;
      }
      u.isobars.clear();
      render::writeGridPng(answer.utility, utilityPngPath(args.png), render::ColorScale::Utility, u);
    }
  }
  if (!args.rosMap.empty()) {
    io::saveRosMap(answer.probability, args.rosMap, io::GreyScale{0.0, 1.0, "probability of success for " + what});
    if (!answer.utility.data().empty()) {
      io::saveRosMap(answer.utility, suffixedPath(args.rosMap, "_utility", ".yaml"),
                     io::finiteRange(answer.utility, "utility for " + what + " [s]"));
      io::saveRosMap(answer.travelSeconds, suffixedPath(args.rosMap, "_travel_time", ".yaml"),
                     io::finiteRange(answer.travelSeconds, "travel time for " + what + " [s]"));
    }
  }
  if (!args.layers.empty()) {
    createOutputDirectory(args.layers, "--layers");
    for (const Layer& layer : answer.layers) {
      render::Overlay overlay = overlayFor(scene, catalog, what + ": " + layer.name.substr(3), args.repellerRadius);
      render::writeGridPng(layer.grid, std::filesystem::path(args.layers) / (layer.name + ".png"),
                           render::ColorScale::Probability, overlay);
      if (!args.rosMap.empty())
        io::saveRosMap(layer.grid, std::filesystem::path(args.layers) / (layer.name + ".yaml"),
                       io::GreyScale{0.0, 1.0, what + ": " + layer.name.substr(3)});
    }
  }
  report.timingMs["total_command"] =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!args.json.empty()) io::saveQueryReport(report, args.json);

  if (!toStdout) {
    std::printf("%s %s: ", names.size() == 2 ? "objects" : "object", report.object.c_str());
    if (!report.best.found) {
      std::printf("no place with a grasp success probability above 0\n");
    } else if (names.size() == 2) {
      std::printf("best place x=%.3f y=%.3f yaw=%.4f p=%.3f, scheme %s (%s: %s arm, %s grasp, edge %d; %s: %s arm, %s grasp, edge %d)\n",
                  report.best.x, report.best.y, report.best.yaw, report.best.p, report.scheme.c_str(),
                  report.parts[0].object.c_str(), std::string(toString(report.parts[0].source.arm)).c_str(),
                  report.parts[0].source.grasp.c_str(), report.parts[0].source.edge, report.parts[1].object.c_str(),
                  std::string(toString(report.parts[1].source.arm)).c_str(), report.parts[1].source.grasp.c_str(),
                  report.parts[1].source.edge);
      std::printf("alone: %s p_max %.3f, %s p_max %.3f\n", report.parts[0].object.c_str(), report.parts[0].pSingleMax,
                  report.parts[1].object.c_str(), report.parts[1].pSingleMax);
    } else {
      std::printf("best place x=%.3f y=%.3f yaw=%.4f p=%.3f (%s arm, %s grasp, table %s edge %d, type %s)\n",
                  report.best.x, report.best.y, report.best.yaw, report.best.p,
                  std::string(toString(report.best.source.arm)).c_str(), report.best.source.grasp.c_str(),
                  report.best.source.table.c_str(), report.best.source.edge, report.best.source.type.c_str());
    }
    std::printf("before obstacles and repeller p_max %.3f; obstacles (%d shapes grown by %.2f m) p_O at best %.3f; "
                "%zu failure(s) repelled\n",
                report.obstacles.basicMax, report.obstacles.shapes, report.obstacles.robotRadius,
                report.obstacles.occupiedAtBest, report.repeller.failures.size());
    if (report.byUtility.found || report.byProbability.found) {
      std::printf("utility (w_success %g s, w_time %g, w_energy %g): u* %s\n", report.weights.wSuccess,
                  report.weights.wTime, report.weights.wEnergy,
                  report.utility ? seconds(*report.utility).c_str() : "none");
      printChoice("best by utility", report.byUtility);
      printChoice("best by probability", report.byProbability);
    }
    std::printf("p_max %.3f, diagnosis %s, query computed in %.2f ms (%d edge problems)\n", report.pMax,
                report.diagnosis.c_str(), report.timingMs.at("overall"), report.edgesComputed);
    // What computing took, not the robot's driving ("travel 73.8 s" above); the JSON keys of
    // timing_ms stay "travel_time" and "utility".
    if (report.timingMs.count("travel_time"))
      std::printf("compute time: travel-time search %.2f ms, utility %.2f ms\n", report.timingMs.at("travel_time"),
                  report.timingMs.at("utility"));
    if (report.plans) printPlans(*report.plans);
  }
  return 0;
}

}  // namespace

Runner addQueryCommand(CLI::App& app) {
  auto args = std::make_shared<QueryArgs>();
  CLI::App* sub = app.add_subcommand(
      "query", "ARPlace for one object or two (obstacles, repeller, utility): best place by utility and by probability, "
               "u*, p*, travel time, arm, edge, grasp, scheme, plans, diagnosis");
  sub->add_option("scene", args->scene, "scene file (*.scene.yaml)")->required();
  sub->add_option("--object", args->object, "object name (required when the scene has several)");
  sub->add_option("--objects", args->objects, "two object names A,B: the place to grasp both at once (RL/LR)");
  sub->add_option("--png", args->png,
                  "write the final probability grid as a PNG picture, and the utility grid beside it as "
                  "<stem>_utility.png ('-': the probability picture to stdout, no utility picture)");
  sub->add_option("--json", args->json, "write the result as JSON ('-' for stdout)");
  sub->add_option("--grid", args->grid,
                  "write the final grid as JSON (OccupancyGrid layout with floats; '-' for stdout)");
  sub->add_option("--layers", args->layers,
                  "directory (created if missing) for a PNG of every intermediate grid: per edge, arm and type, "
                  "merged, unoccupied (1 - p_O), repeller, combined");
  sub->add_option("--ros-map", args->rosMap,
                  "write the final probability grid as a ROS map_server map OUT.yaml + OUT.pgm (mode scale, grey "
                  "= p, white p = 1), the utility and travel time beside it as OUT_utility.yaml and "
                  "OUT_travel_time.yaml (grey = their finite range), and with --layers every layer too");
  sub->add_option("--repeller-radius", args->repellerRadius,
                  "distance at which the repeller of a failure reaches 1 [m], in [0.001, 100] (default 0.25)");
  sub->add_flag("--no-diagnosis", args->noDiagnosis, "skip the diagnosis (it recomputes the query up to twice)");
  sub->add_flag("--plans", args->plans,
                "with --objects A,B: evaluate plans A-E (one at a time, one after the other, both at once; "
                "needs the scene's put_down) and print the table of Fig. 7.15");
  return [args] { return runQuery(*args); };
}

const CommandRegistration queryRegistration{"query", addQueryCommand};

}  // namespace arplace::cli
