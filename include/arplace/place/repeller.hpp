#pragma once
/// @file repeller.hpp
/// The repeller of dissertation 5.8 (Figs. 5.25, 5.26): after a grasp failed from a place, a
/// paraboloid of revolution centred there, 0 at the failed place and 1 at `radius`, values above 1
/// clipped, p_R(c) = min(1, |c - f|^2 / radius^2), multiplied into the ARPlace (eq. 5.6) so that
/// the next query proposes a place elsewhere. With several failures the repellers are multiplied.

#include "arplace/base/types.hpp"
#include "arplace/grid/grid.hpp"

#include <span>

namespace arplace {

/// Bounds of a repeller radius that callers accept from users [m]: a millimetre to far beyond any
/// room (`query --repeller-radius`, the Python module's repeller_radius).
inline constexpr double kMinRepellerRadius = 0.001;
inline constexpr double kMaxRepellerRadius = 100.0;

/// Parameters of the repeller.
struct RepellerOptions {
  double radius = 0.25;  ///< distance at which p_R reaches 1 [m] (Fig. 5.25: diameter 50 cm)
};

/// Writes the product of the repellers of `failures` (world, [m]) evaluated at the cell centres
/// of `out`'s geometry into `out` (1 everywhere when there are none).
/// @throws InvalidInput (field "failures[i]") for a non-finite failure position
/// @throws PreconditionError for a radius that is not positive and finite
void repellerGrid(std::span<const Vector2> failures, const RepellerOptions& options, Grid& out);

/// probability *= p_R per cell (eq. 5.6). Cells further than the radius from every failure are
/// left exactly unchanged.
/// @throws as repellerGrid
void applyRepeller(Grid& probability, std::span<const Vector2> failures, const RepellerOptions& options);

}  // namespace arplace
