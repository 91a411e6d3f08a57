#pragma once
// A synthetic office building as a map_server map would hold it (tests/support): the building-
// size world of the scale benchmark (docs/maps.md, issue 15), written by the project, from which
// scenes/maps/office.pgm is made (tools/make_office_map.cpp).
#include "arplace/geometry/pose.hpp"
#include "arplace/grid/occupancy_map.hpp"

namespace arplace::test {

/// Where the chapter-7 kitchen lies in the office: a case-study pose p is office pose
/// kOfficeKitchenOffset + p (a shift, no rotation).
inline constexpr double kOfficeKitchenOffsetX = 12.7;
inline constexpr double kOfficeKitchenOffsetY = 18.7;

/// The office: a 50 m x 50 m building at 5 cm (1040 x 1040 cells from (-1, -1), unknown outside
/// its 0.2 m outer wall), three corridors 2 m wide along x and three along y, the blocks between
/// them divided into rooms about 5 m wide and 5.5 or 10.8 m deep behind 0.1 m walls, each room with
/// a 1 m door to a corridor and a 1.6 m x 0.8 m desk; one room is the case-study kitchen (interior
/// [13.6, 18.85] x [18.55, 23.9], its door at x 16.7..17.7 on the corridor at y 24..26). Cells are
/// free (0), occupied (100) or unknown (-1), as map_saver writes them.
OccupancyMap syntheticOffice();

}  // namespace arplace::test
