#pragma once
/// @file alignment.hpp
/// Aligning classification boundaries (dissertation 3.4.1): which landmark of one boundary
/// corresponds to which landmark of another.
///
/// Method (a simplification of the dissertation's, documented in docs/learning.md): every boundary
/// keeps `landmarks` points equidistant in arc length along its contour, in counter-clockwise order;
/// only the arc length of the first landmark (the start) is free. Candidate starts are
/// `landmarks * subdivisions` equally spaced arc positions per boundary (a cyclic shift by whole
/// landmark spacings plus a sub-spacing offset). Starting from boundary 0 as the reference mean, we
/// alternate (a) choosing for every boundary the start that minimises the summed squared distances
/// between its landmarks and the current mean, and (b) recomputing the mean as the average of the
/// aligned boundaries, until no start changes. Both steps can only lower the total squared distance
/// to the mean and there are finitely many starts, so the iteration terminates. No rotation,
/// scaling or translation is removed (Procrustes-free): the boundaries live in the robot's RFS and
/// their position is what the model must learn. Order is preserved (cyclic shifts only) and the
/// landmarks stay evenly spread along each boundary.

#include "arplace/geometry/polygon.hpp"

#include <Eigen/Core>
#include <vector>

namespace arplace {

struct AlignmentOptions {
  int landmarks = 20;       ///< landmarks per boundary
  int subdivisions = 8;     ///< candidate starts per landmark spacing (1: whole cyclic shifts only)
  int maxIterations = 100;  ///< safety bound; the iteration normally stops far earlier
  /// true: every boundary's initial start is canonicalStartArc() (the ray from its centroid along
  /// +dx); false: its vertex 0. Either way boundary 0 at its initial start is the first mean.
  bool canonicalStart = true;
};

struct Alignment {
  Eigen::MatrixXd landmarks;     ///< 2L x P: column p = x0, y0, x1, y1, ... of boundary p [m]
  Eigen::VectorXd mean;          ///< 2L: the mean the boundaries were aligned to [m]
  std::vector<double> startArc;  ///< arc length from vertex 0 of each contour to its landmark 0 [m]
  int iterations = 0;            ///< assignment steps performed
  bool converged = false;        ///< no start changed in the last step
  double cost = 0.0;             ///< summed squared distances of all landmarks to the mean [m^2]
};

/// Aligns closed counter-clockwise contours (at least 2 vertices each, positive perimeter).
/// @throws PreconditionError for no contours, a degenerate contour or options out of range
Alignment alignBoundaries(const std::vector<Polygon>& contours, const AlignmentOptions& options = {});

/// The landmarks of column p of a 2L x P matrix as a polygon.
Polygon landmarkPolygon(const Eigen::MatrixXd& landmarks, Eigen::Index column);
/// A polygon flattened to x0, y0, x1, y1, ...
Eigen::VectorXd flatten(const Polygon& polygon);

/// The cyclic shift s (0 <= s < L) minimising sum_k |a[(k + s) mod L] - b[k]|^2 for two landmark
/// vectors of equal length 2L, and that minimum [m^2] in `cost` when given.
int bestCyclicShift(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double* cost = nullptr);

}  // namespace arplace
