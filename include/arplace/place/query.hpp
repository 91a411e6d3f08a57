#pragma once
/// @file query.hpp
/// The ARPlace of one object in the world (dissertation 4.2, 5.3, 5.4, 5.7): every type of its
/// belief, every grasp of the type, every arm of the task and every edge of its table; max over
/// edges, arms and grasps, weighted sum over types. Refinements (obstacles, repeller, two objects,
/// utility, diagnosis) are applied to the result by later stages (pipeline/session.hpp).

#include "arplace/grid/grid.hpp"
#include "arplace/place/catalog.hpp"
#include "arplace/place/edge_arplace.hpp"
#include "arplace/place/scene.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace arplace {

/// Where a cell's probability came from.
struct ArplaceSource {
  std::string type;
  std::string grasp;
  Arm arm = Arm::Right;
  std::string table;
  int edge = 0;
  double yaw = 0.0;  ///< the yaw of a robot facing that edge [rad]
};

/// A named intermediate grid (per type, grasp, arm), for pictures like Fig. 7.20.
struct Layer {
  std::string name;
  Grid grid;
};

struct QueryOptions {
  bool keepLayers = false;  ///< fill ObjectArplace::layers
  /// Fill ObjectArplace::armGrids: per arm and per facing direction, the ARPlace of the object
  /// for that arm alone (needed for two objects, eq. 5.4).
  bool keepArmGrids = false;
};

/// The ARPlace of an object for one arm, from the edges whose robot faces one direction: the max
/// over those edges and the grasps of each type, then the weighted sum over types (eq. 5.5).
struct ArmDirectionGrid {
  Arm arm = Arm::Right;
  double yaw = 0.0;                  ///< facing direction of the robot, the edges' +dx yaw [rad]
  Grid probability;                  ///< world grid, p in [0, 1]
  std::vector<std::int16_t> label;   ///< per cell: index into ObjectArplace::sources, -1 where p = 0
};

/// The probability ARPlace of one object in the world grid.
struct ObjectArplace {
  Grid probability;                  ///< world grid, p in [0, 1]
  std::vector<std::int16_t> label;   ///< per cell: index into `sources`, -1 where p = 0
  std::vector<ArplaceSource> sources;
  std::vector<Layer> layers;
  /// Per arm and facing direction (when QueryOptions::keepArmGrids); directions are those of the
  /// edges of the object's table, edges within 1e-6 rad of one yaw sharing one grid. Only the
  /// (arm, direction) pairs for which some edge had a boundary are present (the others are 0).
  std::vector<ArmDirectionGrid> armGrids;
  std::map<std::string, double> timingMs;  ///< reconstruct, sum, kernel, condition, resample, merge, overall
  int edgesComputed = 0;
  /// A window of the world grid holding every cell > 0 of `probability` and of the arm grids (the
  /// cells the edge ARPlaces reached; computeObjectArplace sets it): outside it every grid is 0
  /// and every label -1, so the stages after the ARPlace work on it rather than on the whole map.
  /// nullopt: not known (an ARPlace made by hand), the whole grid.
  std::optional<CellWindow> support;
  /// `support`, or the whole grid when it is not known.
  CellWindow window() const { return support ? *support : CellWindow::all(probability.geometry()); }
};

/// The RFS localisation uncertainty of `robot` for an edge whose +dx axis has yaw `rfsYaw`.
RfsLocalization localizationInEdgeAxes(const RobotEstimate& robot, double rfsYaw);

/// Computes the ARPlace of `object` on the cells of `world`.
/// @throws InvalidInput if the object's table, a type or a grasp is unknown to scene or catalog
ObjectArplace computeObjectArplace(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                                   const GridGeometry& world, const QueryOptions& options = {});
/// computeObjectArplace into `out`, re-using its grids when they are on `world` (clearing only its
/// old support): the same ARPlace, bit for bit, without allocating world-size grids again.
/// @throws as computeObjectArplace (`out` is then unspecified but valid)
void computeObjectArplaceInto(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                              const GridGeometry& world, const QueryOptions& options, ObjectArplace& out);

/// The best cell of a probability grid with its source. Ties (a plateau of equal p) go to the tied
/// cell deepest inside the plateau (grid.hpp argmaxDeepest), then to row-major order.
struct BestPlace {
  bool found = false;   ///< false when every cell is 0
  double x = 0.0, y = 0.0, yaw = 0.0;
  double p = 0.0;
  ArplaceSource source;
};
BestPlace bestPlace(const ObjectArplace& arplace);
/// The best cell of `probability` (a grid on the cells of `arplace`, e.g. after obstacles and the
/// repeller), with the source `arplace.label` gives for that cell.
/// @throws PreconditionError if the geometries differ
BestPlace bestPlace(const Grid& probability, const ObjectArplace& arplace);
/// The place of cell `cell` (linear index) of `probability` with its source; found = false when its
/// p is not above 0. @throws PreconditionError if the geometries differ or the cell is outside
BestPlace placeAt(const Grid& probability, const ObjectArplace& arplace, std::size_t cell);

}  // namespace arplace
