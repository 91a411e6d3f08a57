#pragma once
/// @file resample.hpp
/// Resampling between grids in different frames (an edge's relative feature space and the world).

#include "arplace/geometry/pose.hpp"
#include "arplace/grid/grid.hpp"

namespace arplace {

/// For every cell of `dst` (in frame D), dst(c) = bilinear interpolation of `src` (in frame S) at
/// the cell centre expressed in S, where `dstFromSrc` maps S coordinates into D. Values of `src`
/// are taken at its cell centres; outside src's cells the value is 0 (interpolated towards 0 over
/// the last half cell). Only the part of dst that src's footprint can reach is visited; the rest of
/// dst is set to 0. dst keeps its geometry. Interpolation weights within 1e-9 cells of 0 or 1 are
/// snapped, so aligned lattices (identity, quarter turns about a cell corner) copy values exactly.
/// @throws PreconditionError if src and dst are the same grid or the pose is not finite
void resampleInto(const Grid& src, const Pose2& dstFromSrc, Grid& dst);

/// resampleInto on the cells `src` can reach only: the returned window of dst (the bilinear support
/// of `src`, clipped to dst) is set, 0 where `src` gives nothing; every other cell of dst is left as
/// it was. Equal to resampleInto where dst was 0 outside the window; work proportional to the window.
CellWindow resampleIntoWindow(const Grid& src, const Pose2& dstFromSrc, Grid& dst);

/// Like resampleInto but nearest-cell instead of bilinear (exact for aligned lattices).
void resampleNearestInto(const Grid& src, const Pose2& dstFromSrc, Grid& dst);

/// Mirrors a grid whose lattice is symmetric about y = 0 (origin.y = -height*resolution/2) across
/// the x-axis: out(ix, iy) = in(ix, height-1-iy). `out` may be `in` (mirrored in place).
/// @throws PreconditionError if not symmetric (|origin.y + height*resolution/2| >= 1e-9 resolution).
void mirrorGridY(const Grid& in, Grid& out);

}  // namespace arplace
