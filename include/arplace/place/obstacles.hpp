#pragma once
/// @file obstacles.hpp
/// The obstacle probability grid p_O of a scene (dissertation 5.5.1-5.5.2) on the cells of an
/// ARPlace, and the combined grasp success probability p = p_S * (1 - p_O) (eq. 5.2, 5.3).
///
/// Every table and every obstacle rectangle is grown by the robot's radius (the Minkowski sum of
/// the outline with a disc: a rectangle becomes a rounded rectangle), so that the robot can be
/// treated as a point. The grown shape is rasterised exactly (a cell is occupied when its centre is
/// inside, grid/rasterize.hpp); the rounded corners are polygons with `discSides` sides that
/// circumscribe the disc, so the grown shape contains the true Minkowski sum and exceeds it by at
/// most radius * (1 / cos(pi / discSides) - 1) (1.2 mm for 0.25 m and 32 sides). With an uncertain
/// (x, y) of the shape, N(mean, covariance), the occupancy of a cell is the probability that the
/// cell's centre lies inside the shape at its true pose: the shape's indicator convolved with the
/// pose distribution, computed exactly with the Gaussian kernel of grid/convolve.hpp (cell masses,
/// truncated at `truncateSigmas`). This replaces the dissertation's sampling of 100-1000 poses. The
/// yaw of an obstacle is taken as certain. Occupancies of overlapping shapes are added and capped at
/// 1 (5.5.1). A scene's map (scene.map) adds its occupied cells as certain obstacles, grown by the
/// same radius (mapOccupancy).

#include "arplace/geometry/polygon.hpp"
#include "arplace/grid/convolve.hpp"
#include "arplace/grid/grid.hpp"
#include "arplace/place/scene.hpp"

#include <span>
#include <string>
#include <vector>

namespace arplace {

/// Parameters of the obstacle grid.
struct ObstacleOptions {
  double robotRadius = 0.25;   ///< growth of every shape [m] (catalog.robotRadius)
  int discSides = 32;          ///< sides of the polygon that circumscribes the robot's disc
  double truncateSigmas = 4.0; ///< reach of the pose kernels [standard deviations]
};

/// One shape the robot's base must not overlap.
struct ObstacleShape {
  std::string name;                        ///< e.g. "tables[0] kitchen_table" or "obstacles[1] chair"
  Polygon outline;                         ///< world frame, counter-clockwise, not grown [m]
  Matrix2 covariance = Matrix2::Zero();    ///< of its (x, y) in W [m^2]
};

/// The shapes of a scene: every table (with tables[].covariance), then every obstacle rectangle.
std::vector<ObstacleShape> sceneObstacleShapes(const Scene& scene);

/// The vertices of a polygon with `sides` sides circumscribing the circle of `radius` about
/// `centre` (counter-clockwise, first vertex at angle pi / sides).
/// @throws PreconditionError for sides < 3 or radius <= 0
Polygon circumscribedDisc(const Vector2& centre, double radius, int sides);

/// Sets to `value` every cell of `grid` whose centre lies in the simple polygon `outline` grown by
/// `radius` [m]: the union of the polygon, the outward rectangle of width `radius` on each edge
/// and a circumscribed disc (circumscribedDisc) at each vertex, which is the Minkowski sum of the
/// polygon and the disc for any simple polygon, convex or not. A radius of 0 rasterises the outline.
/// @throws PreconditionError for a negative or non-finite radius or fewer than 3 sides
void rasterizeGrownPolygon(std::span<const Vector2> outline, double radius, int discSides, Grid& grid,
                           float value = 1.0f);

/// Wall-clock time of the steps [ms].
struct ObstacleTimings {
  double rasterize = 0.0;  ///< grown shapes at their mean pose (the boolean grid, Fig. 5.10 left)
  double kernel = 0.0;     ///< pose kernels
  double condition = 0.0;  ///< convolution with the pose distribution (Fig. 5.10 right)
  double merge = 0.0;      ///< adding into the world grid and capping at 1
  double overall = 0.0;
};

/// Computes obstacle grids; holds its buffers (grids, kernel; the rasteriser's scratch is per
/// thread), so repeated computations of the same scene reuse them.
class ObstacleGrid {
 public:
  /// p_O on the cells of `world`, in [0, 1]. Each shape is computed on a local grid aligned with
  /// the world's lattice that covers the grown shape and its kernel's reach (so a shape just
  /// outside the world still blurs into it), then added into the world grid and capped at 1.
  /// `perShape`, when given, receives each shape's occupancy on the world cells (for pictures).
  /// @throws InvalidInput (naming the shape) for a covariance that is not finite, symmetric and
  ///         positive semi-definite, or whose kernel would exceed 20000 cells
  const Grid& compute(std::span<const ObstacleShape> shapes, const GridGeometry& world,
                      const ObstacleOptions& options, ObstacleTimings* timings = nullptr,
                      std::vector<Grid>* perShape = nullptr);
  const Grid& occupancy() const { return occupancy_; }

 private:
  Grid occupancy_;
  Grid mask_;
  Grid blurred_;
  Grid scratch_;
  Kernel kernel_;
};

/// The occupancy of the scene's map on `world`, grown by `robotRadius` [m] like furniture:
/// growOccupancy(resampleOccupancy(map, map.unknown, world), robotRadius) (grid/occupancy_map.hpp).
/// Its cells are certain: 1 where an occupied map cell (or an unknown one counted as occupied) lies
/// closer than the radius, value / 100 for scale-mode cells between the thresholds. All 0 when
/// the scene has no map.
/// @throws InvalidInput (scene.source, "map") when the scene names a map whose cells are not
///         loaded (a scene from io::parseScene rather than io::loadScene)
Grid mapOccupancy(const Scene& scene, const GridGeometry& world, double robotRadius);

/// acc = min(1, acc + other) per cell: occupancies of overlapping obstacles add (5.5.1).
/// @throws PreconditionError if the geometries differ
void addOccupancy(Grid& acc, const Grid& other);

/// One-shot p_O of a scene's tables, obstacles and map (mapOccupancy) on `world`.
/// @throws InvalidInput as ObstacleGrid::compute and mapOccupancy
Grid obstacleProbability(const Scene& scene, const GridGeometry& world, const ObstacleOptions& options);

/// p = p_S * (1 - p_O) per cell (eq. 5.2). @throws PreconditionError if the geometries differ.
void applyObstacles(Grid& probability, const Grid& occupancy);
/// The same on the cells of `window` only (clipped to the grid): equal to the whole-grid version
/// when `probability` is 0 outside the window.
void applyObstacles(Grid& probability, const Grid& occupancy, const CellWindow& window);

}  // namespace arplace
