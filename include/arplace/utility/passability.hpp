#pragma once
/// @file passability.hpp
/// Which cells the robot's centre may occupy (dissertation 6.2.3, Fig. 6.6): tables and obstacles
/// grown by the robot's radius are impassable, so the robot can be treated as a point.
///
/// Rule: a cell is blocked when its centre lies inside a grown outline, i.e. inside the outline
/// itself or closer than `radius` to it (the Minkowski sum of the outline and an open disc of the
/// robot's radius; a centre exactly at distance `radius` touches and stays free). Pose uncertainty
/// of tables and obstacles is ignored for passability: the mean poses are used. (The probability
/// that a place is occupied is a separate step of the ARPlace, dissertation 5.3.)

#include "arplace/grid/grid.hpp"
#include "arplace/place/scene.hpp"

#include <span>

namespace arplace {

/// Sets every cell of `mask` whose centre lies inside `polygon` (world frame, any orientation,
/// even-odd rule) or closer than `radius` [m] to its boundary to 1 (others untouched). Cost is
/// proportional to the cells of the polygon's bounding box grown by `radius` times its vertices.
/// @throws PreconditionError for a negative or non-finite radius or a non-finite vertex
void markGrownPolygon(Grid& mask, std::span<const Vector2> polygon, double radius);

/// Largest robot radius the engine grows furniture by [m] (a catalog's `robot_radius`).
inline constexpr double kMaxRobotRadius = 5.0;

/// Largest work of blockedCells: cells of each table's and obstacle's bounding box grown by the
/// robot radius times its vertices, summed. A 1000-sided table whose box is 9.8e5 cells, just
/// under the cap, adds 1.4 s to a travel-time query on the development machine.
inline constexpr double kMaxPassabilityWork = 1.0e9;

/// The passability mask of a scene on `geometry`: 1 = blocked (a table or obstacle grown by
/// `robotRadius` [m] covers the cell's centre, or the scene's map is certainly occupied there:
/// mapOccupancy of place/obstacles.hpp is 1), 0 = free. Map cells of scale mode between the
/// thresholds lower the probability of success but do not block, as only 100 is lethal in Nav2's
/// static costmap layer. `map`, when given, is mapOccupancy(scene, geometry, robotRadius) computed
/// before (a session keeps it); else it is computed here when the scene has a map.
/// @throws InvalidInput (source "catalog", field "robot_radius") for a radius outside
///         [0, kMaxRobotRadius]; (source scene.source, field "tables[i]" or "obstacles[i]" of the
///         largest contributor) for work above kMaxPassabilityWork; as mapOccupancy
Grid blockedCells(const Scene& scene, const GridGeometry& geometry, double robotRadius, const Grid* map = nullptr);

}  // namespace arplace
