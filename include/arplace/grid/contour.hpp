#pragma once
/// @file contour.hpp
/// Isobars of a grid by marching squares, and the area above a level (dissertation Fig. 4.9).

#include "arplace/grid/grid.hpp"

#include <vector>

namespace arplace {

/// A polyline in the grid's frame [m]; closed when `closed` (first vertex not repeated).
struct Isoline {
  std::vector<Vector2> points;
  bool closed = false;
};

/// The level set {value = level} of the bilinear interpolant through the cell centres, by marching
/// squares with linear interpolation along cell edges; saddles are resolved by the average of the
/// four corners. The grid is padded with a ring of -infinity so that contours around regions that
/// touch the border are closed (they run through the border cells' centres). A corner counts as
/// above when its value is >= level; NaN counts as below. Contours are oriented with the region
/// above on their left (counter-clockwise around maxima, clockwise around holes); contours that
/// collapse to a point or a line are dropped.
/// @throws PreconditionError if level is not finite
std::vector<Isoline> isolines(const Grid& grid, float level);

/// Area of the cells whose value is >= level [m^2] (NaN cells do not count).
double areaAbove(const Grid& grid, float level);

}  // namespace arplace
