#pragma once
/// @file occupancy_map.hpp
/// The static map of a building as a navigation stack keeps it: ROS's OccupancyGrid, which a
/// map_server map (YAML + image, io/ros_map.hpp, docs/maps.md) loads into; and how its cells reach
/// the cells of an ARPlace (resampleOccupancy, growOccupancy).

#include "arplace/geometry/pose.hpp"
#include "arplace/grid/grid.hpp"

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

namespace arplace {

/// Square cells of `resolution` metres, `width` along the map's x and `height` along its y; cell
/// (0, 0) has its lower-left corner at `origin` (x, y) and row 0 is the bottom row. A value is
/// kUnknownCell (-1), or an occupancy from 0 (free) to 100 (occupied).
struct OccupancyMap {
  int width = 0;
  int height = 0;
  double resolution = 0.05;  ///< [m/cell]
  /// Pose of the lower-left corner of cell (0, 0) in the world [m, rad]. ROS loaders store the yaw
  /// but do not rotate the cells; RViz draws the map rotated by it.
  Pose2 origin;
  std::vector<std::int8_t> cells;  ///< width * height values, row-major from the bottom row

  static constexpr std::int8_t kUnknownCell = -1;

  /// The value of cell (ix, iy); requires 0 <= ix < width, 0 <= iy < height.
  std::int8_t at(int ix, int iy) const {
    return cells[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ix)];
  }
};

/// How the map's unknown cells (and the world outside the map) count: as occupied or as free
/// (scene field `map.unknown`).
enum class UnknownCells { Occupied, Free };

/// Checks a map built in code or read from a file: width and height >= 1 with width * height
/// values, each -1 or 0..100, a finite resolution > 0 and a finite origin.
/// @throws InvalidInput naming `source` and the field ("map.cells", "map.resolution", ...)
void validateOccupancyMap(const OccupancyMap& map, std::string_view source);

/// The world box {xmin, ymin, xmax, ymax} that the map's cells cover: its four corners, rotated
/// by origin.yaw about the origin.
std::array<double, 4> mapExtent(const OccupancyMap& map);

/// The map on the cells of `world`: each world cell takes the largest occupancy, value / 100, of
/// the map cells that overlap it with positive area (touching along an edge does not count), so
/// a wall never thins or vanishes, whatever the two resolutions and however the lattices are
/// shifted or rotated (origin.yaw) against each other; at worst it thickens by one world cell
/// per side. Unknown map cells, and the part of a world cell outside the map, count 1 (Occupied)
/// or 0 (Free). Cost: world cells times the map cells each overlaps.
/// @throws PreconditionError for a map that validateOccupancyMap refuses
Grid resampleOccupancy(const OccupancyMap& map, UnknownCells unknown, const GridGeometry& world);

/// Grows occupied cells by the robot's radius, as furniture is grown (place/obstacles.hpp): out(c)
/// is the largest in(d) over the cells d whose square lies closer than `radius` [m] to c's centre
/// (d = c included). Only cells on the rim of a region of equal or higher value spread (a cell
/// inside one adds nothing its neighbours do not), so the cost is the rim cells times the
/// disc's cells.
/// @throws PreconditionError for a negative or non-finite radius
Grid growOccupancy(const Grid& occupancy, double radius);

}  // namespace arplace
