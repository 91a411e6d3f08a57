#pragma once
/// @file utility.hpp
/// Utility-based ARPlaces (dissertation 6.2, eq. 6.1 with 6.2.1): every utility is measured in
/// seconds,
///
///     u(x, y) = p(x, y) * w_S - w_T * t(x, y) - w_E * e(x, y) / P    if p(x, y) > 0
///     u(x, y) = -infinity                                            if p(x, y) = 0
///
/// with p the (combined) grasp success probability, w_S the importance of success (the time saved
/// by not having to redo the grasp) [s], t the travel time to the cell ending with the yaw the
/// grasp needs [s] (travel_time.hpp; the grasp's own time is omitted as in 6.2.3 because it hardly
/// varies between cells), e the energy of the drive and the grasp [J] (EnergyModel) and P the power
/// with which the battery is recharged [W], so that e / P is the time needed to regain that energy.
/// A cell the robot cannot reach (t = +inf) has u = -infinity too, whatever the weights.
///
/// Numerics: u is computed and compared in double from the cell's p, t and e as the grids store
/// them (float); the weights are bounded to [0, SceneLimits::maxWeight], so u is finite wherever
/// p > 0 and t, e are finite. The choices are made in double; the float utility grids (and a
/// choice's `utility`, the value its grid cell holds) are for pictures and files: cellUtility of a
/// choice's p, seconds and joules gives the double it was chosen by.

#include "arplace/grid/grid.hpp"
#include "arplace/place/query.hpp"
#include "arplace/place/scene.hpp"
#include "arplace/utility/travel_time.hpp"

#include <limits>
#include <string_view>

namespace arplace {

/// The energy of driving to a place and grasping there, and the charger's power.
/// The dissertation gives no energy figures for the B21r (its evaluation uses w_E = 0): the
/// defaults are round stand-in values of the right order for a 120 kg synchro-drive base with
/// two 6-DOF arms (docs/utility.md derives them); calibrate them for a real robot.
struct EnergyModel {
  double joulesPerMetre = 50.0;   ///< drive, forward or backward [J/m]
  double joulesPerRadian = 20.0;  ///< turning in place [J/rad]
  double graspJoules = 400.0;     ///< one grasp with one arm [J]
  double chargeWatts = 100.0;     ///< P: recharging power [W = J/s]
};

/// Checks that every field is finite, the energies >= 0 and chargeWatts > 0.
/// @throws InvalidInput naming `source` and the field, e.g. "energy.charge_watts"
void validateEnergyModel(const EnergyModel& model, std::string_view source = "");

/// Energy of a drive plus one grasp [J]; +inf when the drive is unreachable.
double placeEnergy(const TravelCost& cost, const EnergyModel& model);
/// placeEnergy per cell [J] (float grid, +inf unreachable).
Grid energyGrid(const TravelCostGrids& costs, const EnergyModel& model);

/// Eq. 6.1 for one cell [s]: -inf when p <= 0 (or NaN) or seconds is +inf; a zero weight drops its
/// term (so w_E = 0 needs no energy figure, and joules may then be NaN).
/// @throws PreconditionError if p > 1 or a weight is outside [0, SceneLimits::maxWeight]
double cellUtility(double p, double seconds, double joules, const TaskWeights& weights,
                   const EnergyModel& energy);

/// Eq. 6.1 per cell [s] (float grid, -inf where p = 0 or unreachable). `joules` may be nullptr
/// when weights.wEnergy is 0.
/// @throws PreconditionError if the geometries differ, or joules is nullptr with w_E > 0
Grid utilityGrid(const Grid& probability, const Grid& seconds, const Grid* joules, const TaskWeights& weights,
                 const EnergyModel& energy);

/// A chosen cell with everything that went into its utility.
struct PlaceChoice {
  bool found = false;  ///< false when no cell has a finite utility (resp. p > 0)
  int ix = -1, iy = -1;
  double x = 0.0, y = 0.0;  ///< cell centre, world [m]
  double yaw = 0.0;         ///< required yaw of the cell [rad] (NaN when the cell has none)
  double utility = -std::numeric_limits<double>::infinity();  ///< [s], as the float grid holds it
  double p = 0.0;
  double seconds = std::numeric_limits<double>::infinity();   ///< travel time [s]
  double joules = std::numeric_limits<double>::infinity();    ///< energy [J] (NaN if not computed)
};

/// (x_u*, y_u*) of eq. 6.3: the cell of largest finite utility (cellUtility of the cell's p, seconds
/// and joules, in double); ties go to the higher p, then to the cell deepest inside the region of
/// at least that p (grid.hpp depthInside: the most room for a robot that misses the cell a little;
/// with w_T = 0 a plateau of p = 1 would otherwise be decided on its rim), then to the shorter
/// travel time, then to the first cell in row-major order. `joules` and `requiredYaw` may be
/// nullptr (`joules` only when w_E = 0).
/// @throws PreconditionError if the geometries differ or the weights are out of range
PlaceChoice bestByUtility(const Grid& probability, const Grid& seconds, const Grid* joules, const Grid* requiredYaw,
                          const TaskWeights& weights, const EnergyModel& energy);
/// bestByUtility for a probability grid seen from one travel-time field, visiting only the cells with
/// p > 0 (cost proportional to them, not to the grid): the same choice, bit for bit, as
/// bestByUtility(probability, costs.seconds, &energyGrid(costs, energy), &requiredYaw, weights,
/// energy) with costs = field.costGrids(requiredYaw), for a complete field. On a field of
/// TravelTimePlanner::computeUpTo only the cells reached by field.exactUpTo() are candidates
/// (bestByUtilityWithin; travel_search.hpp says when that choice is the complete field's).
/// @throws PreconditionError if the geometries differ, a weight is negative or not finite, or the
///         charge power is not positive while w_E > 0
PlaceChoice bestByUtilityFrom(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                              const TaskWeights& weights, const EnergyModel& energy);

/// bestByUtilityFrom on a field searched up to `limit` (TravelTimePlanner::computeUpTo; limit <=
/// field.exactUpTo()): the best among the cells of `window` with p > 0 whose travel cost is at most
/// `limit` (those costs are exact), and `pMaxLater` the highest p among the window's other cells
/// with p > 0 (0 when there is none): the cells whose utility is not known at that limit.
/// `window` must hold every cell with p > 0 (supportWindow) for the choice to be the grid's. With
/// `planner` (the one whose search filled `field`), cells blocked in its mask are known to be
/// unreachable (no move enters them) and are not counted in pMaxLater, except the start cell.
/// travel_search.hpp decides with it when the choice is the complete field's.
/// @throws as bestByUtilityFrom, and PreconditionError for limit > field.exactUpTo()
PlaceChoice bestByUtilityWithin(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                                const TaskWeights& weights, const EnergyModel& energy, double limit,
                                const CellWindow& window, double& pMaxLater,
                                const TravelTimePlanner* planner = nullptr);

/// The cell of largest p > 0 (ties to the deepest inside the plateau as bestByUtility, then to the
/// shorter travel time, then row-major), with its utility.
PlaceChoice bestByProbability(const Grid& utility, const Grid& probability, const Grid& seconds,
                              const Grid* joules, const Grid* requiredYaw);

/// The grids and choices of a utility-based ARPlace seen from one travel-time field.
struct UtilityGrids {
  TravelCostGrids costs;     ///< per cell, for its required yaw
  Grid joules;               ///< energy per cell [J]
  Grid utility;              ///< eq. 6.1 [s]
  PlaceChoice byUtility;     ///< (x_u*, y_u*), u*
  PlaceChoice byProbability; ///< (x_p*, y_p*) with its utility and travel time
  /// The cells the last evaluateUtilityInto or utilityGridsWithin wrote; every other cell holds
  /// +inf costs and energy and -inf utility, so the next utilityGridsWithin clears only these.
  CellWindow written;
};

/// field.costGridsInto(requiredYaw), energyGrid, utilityGrid, bestByUtility and bestByProbability
/// in one pass over the cells, into `out` (its buffers are re-used): the same grids and choices,
/// bit for bit, as those five calls in turn (`joules` given to both selectors).
/// @throws PreconditionError if the geometries differ, a weight is negative or not finite, the
///         charge power is not positive while w_E > 0, or a required yaw is infinite
void evaluateUtilityInto(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                         const TaskWeights& weights, const EnergyModel& energy, UtilityGrids& out);

/// The grids of evaluateUtilityInto (costs, energy, utility; not the choices, which `out` keeps) on
/// a field searched at least up to `limit` (<= field.exactUpTo()), for the cells of `window` whose
/// travel cost is at most `limit`, where they are exact; every other cell holds +inf costs and
/// energy and -inf utility. With limit = +inf and the whole grid as the window: the grids of
/// evaluateUtilityInto, bit for bit. travel_search.hpp makes the choices of a bounded field.
/// @throws as evaluateUtilityInto, and PreconditionError for limit > field.exactUpTo()
void utilityGridsWithin(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                        const TaskWeights& weights, const EnergyModel& energy, double limit, const CellWindow& window,
                        UtilityGrids& out);

/// The required final yaw of each cell of an ARPlace: the yaw of a robot facing the edge that
/// gave the cell its probability (ArplaceSource::yaw); NaN where the cell has no source (p = 0).
Grid requiredYawGrid(const ObjectArplace& arplace);
/// requiredYawGrid into `out`, on the ARPlace's support only: `written` is the window this function
/// last wrote `out` on (cleared to NaN when `out` is on the ARPlace's cells, else `out` is made
/// anew) and receives the new one. The same grid, bit for bit.
void requiredYawGridInto(const ObjectArplace& arplace, Grid& out, CellWindow& written);

/// Everything the query needs to report a utility-based ARPlace.
struct PlaceUtility {
  Grid blocked;              ///< passability mask used (1 = blocked)
  TravelTimeField field;     ///< travel time to every state
  TravelCostGrids costs;     ///< per cell, for its required yaw
  Grid joules;               ///< energy per cell [J]
  Grid utility;              ///< eq. 6.1 [s]
  PlaceChoice byUtility;     ///< (x_u*, y_u*), u*
  PlaceChoice byProbability; ///< (x_p*, y_p*) with its utility and travel time
  double travelMs = 0.0;     ///< time for the mask and Dijkstra [ms] (wall clock)
  double utilityMs = 0.0;    ///< time for the cost, energy and utility grids and the choice [ms]
};

/// The utility-based ARPlace of a probability grid (for example ObjectArplace::probability after
/// the obstacle and repeller refinements) whose cells need the final yaws `requiredYaw`
/// (requiredYawGrid), for the robot of `scene` (its mean pose; tables and obstacles grown by
/// `robotRadius` [m]) and the task weights of the scene.
/// @throws PreconditionError if the geometries differ; InvalidInput for a bad motion or energy
///         model or a robot outside the grid
PlaceUtility evaluatePlaceUtility(const Scene& scene, double robotRadius, const Grid& probability,
                                  const Grid& requiredYaw, const MotionModel& motion = {},
                                  const EnergyModel& energy = {});

}  // namespace arplace
