#pragma once
/// @file travel_search.hpp
/// A travel-time field from one start pose, searched only as far as the questions asked of it need
/// (dissertation 6.2.3: the robot needs the time to the places it may choose, not to every cell of
/// a building). The search is TravelTimePlanner's Dijkstra run, stopped at a time limit and resumed
/// with a later one (computeUpTo, resume); every answer equals the answer of a complete field, bit
/// for bit, because it is given only once the states it depends on are settled.
///
/// Two questions:
///  - costTo: the exact cost of one cell (the search runs until that cell is settled);
///  - bestByUtility: the utility-best cell of a probability grid (utility.hpp, eq. 6.1). With
///    w_T > 0, a cell reached later than a limit L has u < p_later * w_S - w_T * L, p_later the
///    highest p among the cells not reached by L. So once the best cell reached by L beats that
///    bound, no later cell can beat or tie it, and the choice is the complete field's. The limits
///    tried are a fixed sequence determined by the grid and the settled states alone (20 s first,
///    then the limit at which the best cell so far would beat the bound, plus a second, kept within
///    1.25 to 1.5 times the last limit; 1.5 times it while no cell is reached), so the limit a
///    choice is decided at (`decidedAt`) does not depend on how far earlier questions drove the
///    search. Cells blocked in the mask are known to be unreachable and never hold a choice back.
///    With w_T = 0 there is no bound: the search runs to completion.
///
/// What a bounded field does not give: the time to cells beyond the limits its questions needed.
/// A caller that wants a whole travel-time map (a picture, the travel-time layer) calls complete().
/// Core library: no I/O.

#include "arplace/geometry/pose.hpp"
#include "arplace/grid/grid.hpp"
#include "arplace/place/scene.hpp"
#include "arplace/utility/travel_time.hpp"
#include "arplace/utility/utility.hpp"

#include <cstddef>
#include <limits>

namespace arplace {

/// The first limit a choice tries [s] (see the file comment); later limits follow from the bound.
inline constexpr double kFirstSearchLimit = 20.0;

/// How a choice is asked of a TravelTimeSearch (bestByUtility).
struct ChoiceOptions {
  /// Receives the limit the choice was decided at [s] (+inf when the search had to complete).
  /// Without it the choice is first tried where the search stands (the same choice, sooner when
  /// earlier questions drove the search far).
  double* decidedAt = nullptr;
  /// Branch and bound: with a finite `giveUpBelow` the caller needs the choice only when `offset`
  /// + its utility can reach giveUpBelow (1e-3 s of margin); once no cell, reached or not, can,
  /// the search stops and the result is not found (`hopeless` set, when given).
  double giveUpBelow = -std::numeric_limits<double>::infinity();
  double offset = 0.0;
  bool* hopeless = nullptr;
  /// A window holding every cell with p > 0 (supportWindow of the grid) when the caller keeps
  /// one; null: found by one pass over the grid.
  const CellWindow* support = nullptr;
};

/// A travel-time field searched on demand (file comment), one per start pose. Neither copyable nor
/// movable (its planner keeps the address of its field): hold it by pointer to pass it around.
class TravelTimeSearch {
 public:
  TravelTimeSearch() = default;
  TravelTimeSearch(const TravelTimeSearch&) = delete;
  TravelTimeSearch& operator=(const TravelTimeSearch&) = delete;

  /// Starts a search from `start` on `blocked` (1 = blocked): settles the start cell's headings that
  /// take no time, nothing more. Re-uses the buffers of an earlier search.
  /// @throws as TravelTimePlanner::compute
  void start(const Grid& blocked, const Pose2& start, const MotionModel& model);

  /// start() from another pose on the mask of the last start() (not copied again).
  /// @throws PreconditionError before any start(); as start() otherwise
  void restart(const Pose2& start, const MotionModel& model);

  /// True once start() was called.
  bool started() const { return started_; }
  /// The field as far as it is searched (TravelTimeField::exactUpTo).
  const TravelTimeField& field() const { return field_; }
  /// The start pose of the search.
  const Pose2& startPose() const { return start_; }

  /// Settles every state up to `seconds` (no-op for an earlier time). @throws InvalidInput for NaN
  void searchUpTo(double seconds);
  /// Settles every reachable state: the complete field of TravelTimePlanner::compute. The choices
  /// of a search completed this way are decided on the complete field at once (`decidedAt` +inf),
  /// not along the sequence of limits: for a small grid, searching all of it costs less than
  /// deciding how far to search.
  void complete();

  /// The exact cost of reaching cell (ix, iy) and ending with yaw `yaw` [rad] (a NaN yaw: any final
  /// yaw, TravelTimeField::costAnyYaw), searching as far as needed; unreachable: +infinity.
  /// @throws PreconditionError outside the grid or for an infinite yaw
  TravelCost costTo(int ix, int iy, double yaw);

  /// The utility-best cell of `probability` with final yaws `requiredYaw` (NaN: any yaw), the choice
  /// bestByUtilityFrom makes on the complete field, bit for bit (file comment; ChoiceOptions).
  /// @throws as bestByUtilityFrom
  PlaceChoice bestByUtility(const Grid& probability, const Grid& requiredYaw, const TaskWeights& weights,
                            const EnergyModel& energy, const ChoiceOptions& options = {});

  /// The cell of largest p > 0 with its utility (bestByProbability on the complete field's grids,
  /// bit for bit): ties to the deepest inside the plateau, then the shorter travel time (searched
  /// for exactly, for the tied cells only), then row-major order. Not found when no cell has p > 0.
  /// @throws as bestByUtilityFrom
  /// `support` as ChoiceOptions::support.
  PlaceChoice bestByProbability(const Grid& probability, const Grid& requiredYaw, const TaskWeights& weights,
                                const EnergyModel& energy, const CellWindow* support = nullptr);

  /// States settled since start() (the start's seeds and every resume).
  std::size_t settledStates() const { return planner_.settledStates(); }

 private:
  TravelTimePlanner planner_;
  TravelTimeField field_;
  Pose2 start_;
  bool started_ = false;
  bool completed_ = false;  // complete() was called since start()
};

}  // namespace arplace
