#pragma once
/// @file scene.hpp
/// The robot's belief about its world (docs/design.md §4): its own pose estimate, tables, obstacles,
/// objects with pose estimates and type beliefs, past failures and the task's weights. A plain
/// value; reading and writing files is in io/scene_yaml.hpp.

#include "arplace/base/types.hpp"
#include "arplace/geometry/pose.hpp"
#include "arplace/geometry/table.hpp"
#include "arplace/grid/grid.hpp"
#include "arplace/grid/occupancy_map.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace arplace {

/// One weighted hypothesis of the robot's position, e.g. a particle of a particle filter.
struct Particle {
  Vector2 position;  ///< world [m]
  double weight = 1.0;
};

/// The robot's estimate of its own base pose.
struct RobotEstimate {
  Pose2 pose;                              ///< mean pose in W
  Matrix3 covariance = Matrix3::Zero();    ///< (x, y, yaw); from a 2x2 the yaw entries are 0
  /// When non-empty, used instead of the covariance (which must then be zero); weights are
  /// relative (>= 0, positive sum).
  std::vector<Particle> particles;
};

/// A rectangle the base must not overlap (docs/design.md §4 `obstacles`).
struct Obstacle {
  std::string name;
  Pose2 pose;               ///< centre and orientation in W
  double length = 0.0;      ///< along the obstacle's x [m]
  double width = 0.0;       ///< along its y [m]
  std::optional<Matrix2> covariance;  ///< of its (x, y) [m^2]
};

/// An object on a table with its estimated pose and type belief.
struct SceneObject {
  std::string name;
  std::string table;                     ///< name of the table it stands on
  Vector2 position = Vector2::Zero();    ///< world (x, y) [m]
  std::optional<double> yaw;             ///< world yaw [rad]; nullopt = uniform over (-pi, pi]
  /// (x, y, yaw); yaw entries ignored when yaw is unknown; from a 2x2 in the file they are 0
  Matrix3 covariance = Matrix3::Zero();
  std::vector<std::pair<std::string, double>> types;  ///< belief over types, sums to 1, file order
};

/// The task's importance weights (dissertation 6.2).
struct TaskWeights {
  std::vector<Arm> arms{Arm::Right, Arm::Left};
  double wSuccess = 30.0;  ///< [s]
  double wTime = 0.0;      ///< [1]
  double wEnergy = 0.0;
  /// Time of one manipulation step (a grasp or a put-down) in plans (utility/plans.hpp,
  /// dissertation 7.5.2: 20 s) [s]; file `task.manipulation_s`.
  double manipulationSeconds = 20.0;
  /// Transformational rule of 5.6.3.3: grasp both objects from one place when p12 there is at
  /// least this; file `task.two_object_threshold`, in [0, 1].
  double twoObjectThreshold = 0.85;
};

/// Grid settings: resolution and optional world bounds [xmin, ymin, xmax, ymax].
struct GridSpec {
  double resolution = 0.05;  ///< [m]
  std::optional<std::array<double, 4>> bounds;
};

/// Monte-Carlo settings.
struct SamplingSpec {
  int objectSamples = 100;
  std::uint64_t seed = 1;
};

/// The static map a scene stands on (docs/design.md §10, scene field `map`): a ROS map_server map
/// whose occupied cells are certain obstacles of the base and block travel.
struct SceneMap {
  std::string file;  ///< as written in the scene (relative to the scene file's directory)
  UnknownCells unknown = UnknownCells::Occupied;
  /// The map's cells: io::loadScene reads them (parseScene reads no files and leaves this empty;
  /// a query then refuses the scene). Shared, so that copies of a scene share one map.
  std::shared_ptr<const OccupancyMap> cells;
};

struct Scene {
  int version = 1;
  GridSpec grid;
  SamplingSpec samples;
  RobotEstimate robot;
  std::vector<Table> tables;
  std::vector<Obstacle> obstacles;
  std::vector<SceneObject> objects;
  std::vector<Vector2> failures;   ///< places where a grasp already failed (repeller, 5.8)
  TaskWeights task;
  std::string models = "../models";  ///< model directory as written in the file (relative to it)
  std::optional<Pose2> putDown;    ///< e.g. a dishwasher, for plans
  std::optional<SceneMap> map;     ///< the building's map, when the scene has one
  /// Where the scene came from (its file, as parseScene's source): errors found while answering
  /// a query name it.
  std::string source = "scene";

  /// nullptr when absent.
  const Table* findTable(const std::string& name) const;
  const SceneObject* findObject(const std::string& name) const;
};

/// The world grid of a scene: `grid.bounds` when given, else the bounding box of the tables, the
/// obstacles and the robot grown by `margin` [m] on every side, and of the map's cells (mapExtent)
/// when the map is loaded.
GridGeometry sceneGridGeometry(const Scene& scene, double margin = 1.2);

/// Largest grid (width * height cells) that validateScene accepts for sceneGridGeometry(scene).
inline constexpr double kMaxSceneGridCells = 4.0e6;

/// The limits of a scene (docs/scene-format.md, "Limits"), checked by validateScene. Every number
/// and count a scene can set is bounded: within these ranges no computation of the engine overflows
/// (sizes in cells are computed in double and capped), and the largest accepted scene is answered
/// in seconds with bounded memory.
struct SceneLimits {
  static constexpr double maxCoordinate = 1.0e5;     ///< |x|, |y| of every position in W [m]
  static constexpr double maxLength = 1000.0;        ///< sizes, round radius, |vertex| in T [m]
  static constexpr double maxHeight = 10.0;          ///< table height [m]
  static constexpr double minResolution = 0.01;      ///< grid.resolution [m]
  static constexpr double maxResolution = 1.0;       ///< grid.resolution [m]
  static constexpr double maxWeight = 1.0e6;         ///< w_success [s], w_time [1], w_energy [1]
  static constexpr double maxManipulationSeconds = 1.0e6;  ///< task.manipulation_s [s]
  /// Largest standard deviation of a convolved position (robot, table, obstacle covariances), in
  /// cells of grid.resolution: the kernel then spans at most 81 x 81 cells.
  static constexpr double maxSigmaCells = 10.0;
  static constexpr double maxObjectSigma = 1.0;      ///< object position standard deviation [m]
  static constexpr double maxYawSigma = 2.0 * kPi;   ///< yaw standard deviations [rad]
  /// Largest distance of a robot particle from the robot's mean pose, in cells of grid.resolution
  /// (the particle kernel's radius).
  static constexpr double maxParticleCells = 100.0;
  static constexpr int maxObjectSamples = 100000;    ///< samples.object
  static constexpr std::size_t maxTables = 64;
  static constexpr std::size_t maxTableVertices = 1000;   ///< per table outline (also round sides)
  static constexpr std::size_t maxObstacles = 256;
  static constexpr std::size_t maxObjects = 256;
  static constexpr std::size_t maxTypes = 32;             ///< types of one object's belief
  static constexpr std::size_t maxParticles = 10000;
  static constexpr std::size_t maxFailures = 10000;
};

/// Checks cross-field consistency that a file parser cannot see field by field (objects on known
/// tables, unique names, type beliefs summing to 1 within 1e-6, covariances PSD, at least one arm),
/// and repeats the per-field range checks of the file format for scenes built in code: finite
/// numbers, version 1, bounds with xmin < xmax and ymin < ymax, particle weights >= 0 with a
/// positive sum (and then a zero covariance), table outlines simple and counter-clockwise, heights
/// and sizes > 0, each object's position inside its table's outline, distinct arms, non-negative
/// task weights, a non-empty `models`, a map with a non-empty `file` whose cells, when loaded,
/// pass validateOccupancyMap, every number and count within SceneLimits and a grid of at most
/// kMaxSceneGridCells cells.
/// @throws InvalidInput naming `source` and the field, e.g.
///         "scene.yaml: objects[1].on: unknown table 'counter'"
void validateScene(const Scene& scene, std::string_view source);

}  // namespace arplace
