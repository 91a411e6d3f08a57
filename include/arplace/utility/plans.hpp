#pragma once
/// @file plans.hpp
/// Plans for two objects and their overall utility (dissertation 7.5.2, Figs. 7.14, 7.15, 7.18),
/// and the transformational rule of 5.6.3.3 as an alternative selector.
///
/// The five plans of 7.5 (obj1 = the first object of the pair, obj2 the second):
///
///   A) grasp obj1 | put obj1 at the put-down place | grasp obj2 | put obj2     4 manipulations
///   B) grasp obj2 | put obj2 at the put-down place | grasp obj1 | put obj1     4 manipulations
///   C) grasp obj1 | grasp obj2 with the other arm | put both                   3 manipulations
///   D) grasp obj2 | grasp obj1 with the other arm | put both                   3 manipulations
///   E) grasp both from one place (scheme RL or LR, two_objects.hpp) | put both 2 manipulations
///
/// Steps. Every grasp step is an ARPlace query from the pose where the previous step left the robot
/// (7.5.2: "every two consecutive steps ... can be seen as an ARPLACE query"): its place is the
/// utility-best cell (bestByUtility, eq. 6.1 with the scene's weights) of the step's probability
/// grid, with the travel time from that pose, ending with the yaw the grasp needs. A and B grasp
/// each object with any arm (the object's own ARPlace; the second grasp starts at the put-down
/// pose). C and D grasp the second object with the arm the first grasp left free: both arm
/// assignments (first grasp right, second left, and the other way) are evaluated and the one of
/// higher plan utility is kept (7.5.2: "the robot has to decide whether to perform the first or the
/// second grasping action with the suboptimal left arm"). E uses the utility-best cell of the
/// two-object place p12 (eq. 5.4). Every put step is done at the scene's put-down pose
/// (docs/design.md §4 `put_down`, e.g. a dishwasher), reached with its yaw.
///
/// Time. t(plan) = sum of the travel legs (robot pose -> place -> ... -> put-down pose, each by
/// travel time, travel_time.hpp) + (number of manipulation steps) * TaskWeights::manipulationSeconds
/// (default 20 s). This reproduces Fig. 7.14: t(A) = 56.5 + 40.0 + 35.2 + 35.2 + 4 * 20 = 246.9 s.
///
/// Utility [s]. u(plan) = (p_obj1 + p_obj2) * w_S - w_T * t(plan) - w_E * e(plan) / P, where p_obj
/// is the success probability of grasping that object in the plan (for E each object's own factor
/// at the two-object place, as in Fig. 7.15: 0.847 and 0.718), and e(plan) the energy of the legs
/// (EnergyModel per metre and radian) plus EnergyModel::graspJoules per object grasped or put down.
/// The energy term is dropped when w_E = 0. Check with Fig. 7.14: u(A) = 0.900 * 30 + 0.861 * 30 -
/// 0.1 * 246.9 = 28.1 s. A plan with a step that has no place (p = 0 everywhere, or no reachable
/// cell, or the arm it needs is not in the task) is infeasible: utility -infinity, never chosen.
///
/// Selectors. `best`: the feasible plan of highest utility (ties go to the earlier letter).
/// `byThreshold` (transformational planning, 5.6.3.3): E when p12 at E's place is at least
/// TaskWeights::twoObjectThreshold (default 0.85), else the best of the one-object-at-a-time plans
/// A-D by utility (E after all when none of A-D is feasible).
///
/// Travel time. Every leg is read from a travel-time search (travel_search.hpp) that runs only as
/// far as its question needs: the utility-best cell of a grid, or the exact cost of one cell. The
/// robot's search is the session's (given), the others are kept between calls (PlanFieldCache).
/// Legs ending at the put-down pose are read from one search backwards from the put-down pose
/// (forward and backward speeds and left and right turns swapped): on the lattice of
/// travel_time.hpp a reversed path has the same time, so this equals a forward search from each
/// place (the put-down cell must be passable; a leg from a blocked cell falls back to a forward
/// search). Other legs search forwards from their start pose. A full evaluation uses at most 6
/// searches besides the robot's (from the put-down pose forwards and backwards, and from each
/// first-grasp place of C and D); a motion model that is its own reversal (equal forward and
/// backward speeds and equal turn speeds, as the B21r's) needs one at the put-down pose, and an arm
/// assignment of C or D whose upper bound (its first place, the best probability of its second
/// grid, the direct drive from its first place to the put-down pose) is below what the other
/// assignment achieved is not driven at all: typically 3 searches. The search from a first-grasp
/// place stops as soon as its plan cannot reach the other assignment's utility (branch and bound).
/// Every choice and cost is that of complete fields, bit for bit (tested).
///
/// Core library: no I/O.

#include "arplace/base/types.hpp"
#include "arplace/geometry/pose.hpp"
#include "arplace/grid/grid.hpp"
#include "arplace/place/query.hpp"
#include "arplace/place/scene.hpp"
#include "arplace/place/two_objects.hpp"
#include "arplace/utility/travel_search.hpp"
#include "arplace/utility/travel_time.hpp"
#include "arplace/utility/utility.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace arplace {

/// The plans of 7.5 (see the file comment).
enum class PlanKind : std::int8_t { A = 0, B = 1, C = 2, D = 3, E = 4 };
inline constexpr int kPlanCount = 5;
/// "A" .. "E".
std::string_view toString(PlanKind kind);
/// One line: e.g. "grasp cup1 | put cup1 | grasp glass2 | put glass2" with the given names.
std::string describePlan(PlanKind kind, const std::string& first, const std::string& second);

/// What a plan step does.
enum class PlanStepKind : std::int8_t {
  Grasp = 0,      ///< grasp one object with one arm
  GraspBoth = 1,  ///< grasp both objects from one place, one per arm (eq. 5.4)
  Put = 2,        ///< put one object down at the put-down pose
  PutBoth = 3,    ///< put both objects down at the put-down pose
};
/// "grasp", "grasp_both", "put", "put_both".
std::string_view toString(PlanStepKind kind);

/// One step: drive from where the previous step left the robot to `place`, then manipulate.
struct PlanStep {
  PlanStepKind kind = PlanStepKind::Grasp;
  std::vector<int> objects;  ///< 0 = first object of the pair, 1 = second (both for *Both)
  std::vector<Arm> arms;     ///< the arm of each object in `objects` (grasp steps; empty for puts)
  std::vector<double> p;     ///< success probability of each object's grasp (empty for puts)
  Pose2 place;               ///< where the robot stands, facing the required yaw (world)
  int ix = -1, iy = -1;      ///< the cell of a grasp place (-1 for the put-down pose)
  double utility = -std::numeric_limits<double>::infinity();  ///< eq. 6.1 of the grasp's cell [s] (puts: NaN)
  double driveSeconds = std::numeric_limits<double>::infinity();  ///< the leg to `place` [s]
  double driveMetres = std::numeric_limits<double>::infinity();   ///< [m]
  double driveRadians = std::numeric_limits<double>::infinity();  ///< [rad]
  double manipulationSeconds = 0.0;  ///< TaskWeights::manipulationSeconds [s]
};

/// One plan with its figures (a row of Fig. 7.15).
struct PlanEvaluation {
  PlanKind kind = PlanKind::A;
  bool feasible = false;
  std::string note;                    ///< why it is infeasible (empty when feasible)
  std::vector<PlanStep> steps;         ///< in execution order (as far as they could be planned)
  std::array<double, 2> p{0.0, 0.0};   ///< success probability of grasping the first / second object
  std::array<Arm, 2> arm{Arm::Right, Arm::Right};  ///< the arm that grasps the first / second object
  double driveSeconds = std::numeric_limits<double>::infinity();  ///< sum of the legs [s]
  double manipulationSeconds = 0.0;    ///< manipulation steps x TaskWeights::manipulationSeconds [s]
  double seconds = std::numeric_limits<double>::infinity();       ///< t(plan) [s]
  double joules = std::numeric_limits<double>::infinity();        ///< e(plan) [J]
  double utility = -std::numeric_limits<double>::infinity();      ///< u(plan) [s]
};

/// One way of grasping one object as a grid ready for planning (on the world grid).
struct GraspPlaceGrid {
  Grid probability;               ///< final p (after obstacles and repeller), in [0, 1]
  Grid requiredYaw;               ///< final yaw the grasp needs [rad], NaN where p = 0
  std::vector<std::int8_t> arm;   ///< per cell: 0 = Arm::Right, 1 = Arm::Left, -1 where p = 0
  /// A window holding every cell with p > 0 when known (makePlanObject sets it): the choices visit
  /// only it, and makePlanObjectInto clears only it when it re-uses the grids.
  std::optional<CellWindow> support;
};

/// An object of the pair for planning.
struct PlanObject {
  std::string name;
  GraspPlaceGrid anyArm;              ///< the object's ARPlace (A, B): best of all arms
  std::array<GraspPlaceGrid, 2> arms; ///< indexed by static_cast<int>(Arm): that arm only (C, D);
                                      ///< all p = 0 for an arm that is not in the task
  const GraspPlaceGrid& byArm(Arm a) const { return arms[static_cast<std::size_t>(a)]; }
};

/// The two-object place for planning (E).
struct BothPlaceGrid {
  Grid probability;                   ///< final p12 (after obstacles and repeller), in [0, 1]
  Grid requiredYaw;                   ///< facing direction of the best product [rad], NaN where p12 = 0
  Grid pFirst;                        ///< the first object's factor x the same refinement (obstacles, repeller)
  Grid pSecond;                       ///< the second object's factor x the same refinement
  std::vector<GraspScheme> scheme;    ///< per cell; None where p12 = 0
  std::optional<CellWindow> support;  ///< holds every cell with p12 > 0, when known (as GraspPlaceGrid's)
};

/// Builds a PlanObject from an ARPlace computed with QueryOptions::keepArmGrids. The refinements
/// of the query pipeline are applied in its order: x (1 - p_O) (applyObstacles) when `occupancy`
/// is given, then x `repeller` when given. anyArm uses arplace.probability and the cell's source
/// (requiredYawGrid); arms[a] is the max over the facing directions of arm a's grids.
/// @throws PreconditionError if the geometries differ or the arm grids are missing (with sources)
PlanObject makePlanObject(const std::string& name, const ObjectArplace& arplace, const Grid* occupancy,
                          const Grid* repeller);
/// makePlanObject into `out`, re-using its grids when they have the ARPlace's geometry: the same
/// result, bit for bit, at the cost of the ARPlace's support (its window) rather than the grid's.
void makePlanObjectInto(const std::string& name, const ObjectArplace& arplace, const Grid* occupancy,
                        const Grid* repeller, PlanObject& out);

/// Builds the two-object place from combineTwoObjects' result and the two ARPlaces it combined,
/// with the same refinements applied (to p12 and to each factor) as makePlanObject.
/// @throws PreconditionError if the geometries differ
BothPlaceGrid makeBothPlaceGrid(const TwoObjectArplace& two, const ObjectArplace& first, const ObjectArplace& second,
                                const Grid* occupancy, const Grid* repeller);
/// makeBothPlaceGrid into `out`, re-using its grids as makePlanObjectInto does.
void makeBothPlaceGridInto(const TwoObjectArplace& two, const ObjectArplace& first, const ObjectArplace& second,
                           const Grid* occupancy, const Grid* repeller, BothPlaceGrid& out);

/// The world the plans run in.
struct PlanWorld {
  Grid blocked;          ///< passability mask (passability.hpp blockedCells), on the world grid
  Pose2 robot;           ///< the robot's (mean) pose, world
  Pose2 putDown;         ///< the put-down pose, world (docs/design.md §4 `put_down`)
  TaskWeights task;      ///< weights, manipulationSeconds, twoObjectThreshold
  MotionModel motion;
  EnergyModel energy;
};

/// Builds the world of a scene: blockedCells(scene, geometry, robotRadius), its robot pose, task
/// and put-down pose.
/// @throws InvalidInput (field "put_down") when the scene has no put-down pose
PlanWorld makePlanWorld(const Scene& scene, const GridGeometry& geometry, double robotRadius,
                        const MotionModel& motion = {}, const EnergyModel& energy = {});

/// The five plans and both selectors.
struct TwoObjectPlans {
  std::array<std::string, 2> objects;         ///< the pair, in order (obj1, obj2)
  std::array<PlanEvaluation, kPlanCount> plans; ///< A..E in order (index = static_cast<int>(PlanKind))
  std::optional<PlanKind> best;               ///< highest utility among the feasible plans
  std::optional<PlanKind> byThreshold;        ///< the rule of 5.6.3.3 (file comment)
  double twoObjectP = 0.0;                    ///< p12 at E's place (0 when E has no place)
  double threshold = 0.85;                    ///< TaskWeights::twoObjectThreshold used
  int dijkstraRuns = 0;                       ///< travel-time searches started (not the given robot's)
  std::size_t statesSettled = 0;              ///< search states settled by this evaluation (not in a given robot search)
  double ms = 0.0;                            ///< wall clock of the evaluation [ms]
  const PlanEvaluation& plan(PlanKind k) const { return plans[static_cast<std::size_t>(k)]; }
};

/// The travel-time searches of evaluatePlans that do not start at the robot, kept between calls (by
/// a session, say, whose robot moves while the world stays): the searches at the put-down pose and
/// from grasp places (the first places of C and D, the blocked-cell fallback of a put leg), keyed by
/// their exact start pose, each as far as earlier questions drove it. A search depends only on the
/// passability mask, the start pose and the motion model, so a kept search answers as a new one
/// would, bit for bit. evaluatePlans empties the cache when the mask, the motion model or the
/// put-down pose differ from those it was filled with. At most `capacity` searches from grasp places
/// are kept (the oldest is dropped first); a search holds 16 bytes per cell and heading (1.2 MB for
/// the 100 x 90 cells of the case study, 138 MB for the 1040 x 1040 cells of the office) and the
/// mask once more.
class PlanFieldCache {
 public:
  explicit PlanFieldCache(std::size_t capacity = 8) : capacity_(capacity) {}
  /// Forgets every search (keeping their buffers for the next ones).
  void clear();
  /// Searches kept (put-down searches included; not the spare buffers).
  std::size_t size() const;
  /// Searches served from the cache / started, since construction.
  int hits() const { return hits_; }
  int misses() const { return misses_; }

 private:
  friend struct PlanFieldAccess;
  struct Entry {
    Pose2 start;
    std::shared_ptr<TravelTimeSearch> search;
  };
  // Moves `f` to the spare searches when nothing else holds it (its buffers are re-used: a fresh
  // field of 1 MB costs more in page faults than the search that fills it).
  void recycle(std::shared_ptr<TravelTimeSearch>&& f);
  std::size_t capacity_;
  bool filled_ = false;
  std::vector<float> blocked_;
  GridGeometry geometry_;
  MotionModel motion_;
  Pose2 putDown_;
  std::shared_ptr<TravelTimeSearch> toPutDown_, fromPutDown_;
  std::vector<Entry> fromPlaces_;  // oldest first
  std::vector<std::shared_ptr<TravelTimeSearch>> spare_;
  int hits_ = 0, misses_ = 0;
};

/// Evaluates plans A-E (file comment). `fromRobot` may be the travel-time search from world.robot
/// on world.blocked with world.motion (it is then used and driven further as needed, else a new one
/// is started); `cache` keeps the other searches between calls (PlanFieldCache). The result does
/// not depend on whether they are given, except for `dijkstraRuns` and `statesSettled`. All grids
/// must share world.blocked's geometry.
/// @throws PreconditionError if the geometries differ or `fromRobot` is not started; InvalidInput
///         for a bad motion or energy model, negative weights or manipulation time, a robot or
///         put-down pose outside the grid
TwoObjectPlans evaluatePlans(const PlanWorld& world, const PlanObject& first, const PlanObject& second,
                             const BothPlaceGrid& both, TravelTimeSearch* fromRobot = nullptr,
                             PlanFieldCache* cache = nullptr);

/// u(plan) of the file comment [s]: (pFirst + pSecond) * w_S - w_T * seconds - w_E * joules / P (the
/// energy term dropped when w_E = 0); -infinity when seconds is not finite.
/// @throws PreconditionError for a negative or non-finite weight, or P <= 0 while w_E > 0
double planUtility(double pFirst, double pSecond, double seconds, double joules, const TaskWeights& task,
                   const EnergyModel& energy = {});

/// The selector of 5.6.3.3 alone on evaluated plans: E when it is feasible and its p12 >= threshold,
/// else the best feasible of A-D, else E when feasible; nullopt when no plan is feasible.
std::optional<PlanKind> selectByThreshold(const std::array<PlanEvaluation, kPlanCount>& plans, double twoObjectP,
                                          double threshold);

}  // namespace arplace
