// `arplace traveltime SCENE --to X,Y,YAW [--png FILE] [--json FILE]`: the robot's estimated travel
// time from its mean pose to a target pose (dissertation 6.2.3; docs/utility.md).
#include "commands.hpp"

#include "arplace/base/error.hpp"
#include "arplace/geometry/pose.hpp"
#include "arplace/io/atomic_file.hpp"
#include "arplace/io/catalog_yaml.hpp"
#include "arplace/io/scene_yaml.hpp"
#include "arplace/render/png.hpp"
#include "arplace/utility/passability.hpp"
#include "arplace/utility/travel_time.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>

namespace arplace::cli {
namespace {

// Bounds of --speed [m/s] and --turn-speed [deg/s]: beyond them a travel time is 0 or overflows.
constexpr double kMinSpeed = 0.001, kMaxSpeed = 100.0;
constexpr double kMinTurnSpeedDeg = 0.01, kMaxTurnSpeedDeg = 36000.0;

struct TravelTimeArgs {
  std::string scene;
  std::string to;
  std::string png;
  std::string json;
  double speed = MotionModel{}.forwardSpeed;                    // [m/s]
  double turnSpeedDeg = MotionModel{}.turnLeftSpeed * 180 / kPi;  // [deg/s]
};

// "X,Y,YAW" -> pose; three finite numbers, nothing else.
Pose2 parseTarget(const std::string& text) {
  double v[3];
  std::size_t start = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',', start);
    if ((i < 2) != (comma != std::string::npos))
      throw InvalidInput("", "--to", "expected X,Y,YAW (metres, metres, radians), got '" + text + "'");
    const std::string part = text.substr(start, i < 2 ? comma - start : std::string::npos);
    char* end = nullptr;
    v[i] = std::strtod(part.c_str(), &end);
    if (part.empty() || end == part.c_str() || *end != '\0' || !std::isfinite(v[i]))
      throw InvalidInput("", "--to", "expected X,Y,YAW as three finite numbers, got '" + text + "'");
    start = comma + 1;
  }
  return {v[0], v[1], normalizeAngle(v[2])};
}

// A thin arrow from p along yaw, `length` metres long, as a closed outline.
std::vector<Vector2> arrow(const Vector2& p, double yaw, double length) {
  const Vector2 d(std::cos(yaw), std::sin(yaw));
  const Vector2 n(-d.y(), d.x());
  const Vector2 tip = p + length * d;
  const Vector2 back = tip - 0.35 * length * d;
  return {p, back, back + 0.2 * length * n, tip, back - 0.2 * length * n, back};
}

std::string formatNumber(double v) {
  std::ostringstream s;
  s.precision(15);
  s << v;
  return s.str();
}

int runTravelTime(const TravelTimeArgs& args) {
  const Pose2 target = parseTarget(args.to);
  requireInRange("--speed", args.speed, kMinSpeed, kMaxSpeed, "m/s");
  requireInRange("--turn-speed", args.turnSpeedDeg, kMinTurnSpeedDeg, kMaxTurnSpeedDeg, "deg/s");
  const bool toStdout = checkOutputOptions({{"--json", args.json}, {"--png", args.png}});
  MotionModel model;
  model.forwardSpeed = model.backwardSpeed = args.speed;
  model.turnLeftSpeed = model.turnRightSpeed = args.turnSpeedDeg * kPi / 180.0;
  validateMotionModel(model, "");

  const Scene scene = io::loadScene(args.scene);
  // Only the robot's radius is needed: the catalog is parsed and checked, its models not loaded.
  const std::filesystem::path catalogPath = io::modelsDirectory(scene, args.scene) / "catalog.yaml";
  const ModelCatalog catalog = io::parseCatalog(io::readFile(catalogPath), catalogPath.string(), nullptr);

  const GridGeometry world = sceneGridGeometry(scene);
  const auto outside = [&](const Vector2& p) { return !world.cellOf(p).has_value(); };
  const std::string box = "[" + formatNumber(world.origin.x()) + ", " + formatNumber(world.upperCorner().x()) +
                          "] x [" + formatNumber(world.origin.y()) + ", " + formatNumber(world.upperCorner().y()) + "]";
  if (outside(scene.robot.pose.translation()))
    throw InvalidInput(args.scene, "robot.pose", "outside the scene's grid " + box);
  if (outside(target.translation()))
    throw InvalidInput("", "--to", "target (" + formatNumber(target.x) + ", " + formatNumber(target.y) +
                                      ") is outside the scene's grid " + box);

  const Grid blocked = blockedCells(scene, world, catalog.robotRadius);
  TravelTimePlanner planner;
  TravelTimeField field;
  planner.compute(blocked, scene.robot.pose, model, field);
  const TravelCost cost = field.costTo(target.translation(), target.yaw);

  if (!args.json.empty()) {
    nlohmann::json out;
    if (cost.reachable()) {
      out = {{"seconds", cost.seconds}, {"reachable", true}, {"metres", cost.metres}, {"radians", cost.radians}};
    } else {
      out = {{"seconds", nullptr}, {"reachable", false}, {"metres", nullptr}, {"radians", nullptr}};
    }
    io::writeFileAtomically(args.json, out.dump(2) + "\n");
  }
  if (!args.png.empty()) {
    // Fig. 6.6: the time to every cell ending with the target's yaw, drawn on the utility scale as
    // -seconds (blue = near, red = far); unreachable cells (-inf) are black.
    Grid picture = field.timeGrid(target.yaw);
    for (float& v : picture.data()) v = -v;
    render::Overlay overlay;
    overlay.scene = &scene;
    overlay.robotRadius = catalog.robotRadius;
    overlay.best = target.translation();
    overlay.isobars.clear();
    overlay.polygons.push_back(arrow(target.translation(), target.yaw, 0.3));
    overlay.polygons.push_back(arrow(scene.robot.pose.translation(), scene.robot.pose.yaw, 0.3));
    char title[160];
    std::snprintf(title, sizeof title, "travel time [-s] ending at yaw %.2f rad; to target: %s", target.yaw,
                  cost.reachable() ? (formatNumber(std::round(cost.seconds * 10) / 10) + " s").c_str() : "unreachable");
    overlay.title = title;
    overlay.colourBarLabel = "-travel time [s]";
    render::writeGridPng(picture, args.png, render::ColorScale::Utility, overlay);
  }
  if (!toStdout) {
    if (cost.reachable()) std::printf("%.3f\n", cost.seconds);
    else std::printf("inf\n");
  }
  return 0;
}

}  // namespace

Runner addTravelTimeCommand(CLI::App& app) {
  auto args = std::make_shared<TravelTimeArgs>();
  CLI::App* sub = app.add_subcommand(
      "traveltime", "estimated travel time from the robot's pose to a target pose (dissertation 6.2.3)");
  sub->add_option("scene", args->scene, "scene file (*.scene.yaml)")->required();
  sub->add_option("--to", args->to, "target pose X,Y,YAW (world, metres and radians); the robot ends facing YAW")
      ->required();
  sub->add_option("--png", args->png, "write the travel-time map (Fig. 6.6) as a PNG picture ('-' for stdout)");
  sub->add_option("--json", args->json, "write {\"seconds\", \"reachable\", ...} as JSON ('-' for stdout)");
  sub->add_option("--speed", args->speed, "forward and backward speed [m/s], in [0.001, 100] (default 0.1, the B21r)");
  sub->add_option("--turn-speed", args->turnSpeedDeg, "turning speed [deg/s], in [0.01, 36000] (default 6, the B21r)");
  return [args] { return runTravelTime(*args); };
}

const CommandRegistration traveltimeRegistration{"traveltime", addTravelTimeCommand};

}  // namespace arplace::cli
