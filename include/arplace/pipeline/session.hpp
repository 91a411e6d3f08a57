#pragma once
/// @file session.hpp
/// The robot's belief over time and its ARPlaces, kept up to date incrementally (least-commitment
/// planning, dissertation 4.4 and 7.4-7.7): a session holds a Scene (robot estimate, tables,
/// obstacles, objects with pose estimates and type beliefs, failures, task weights) and the model
/// catalog, accepts updates as data arrives, and after each update recomputes only the stages of
/// the pipeline (docs/design.md §1) that the update touched, then reports the best place of every
/// object, the best two-object place and, with two objects and a put-down place, the best plan.
/// The one-shot query (report.hpp answerQuery) is a new session's first result.
///
/// The stages and their inputs (each is recomputed exactly when one of its inputs changed;
/// `SessionCounters` counts every recomputation):
///
///   stage           computed by                            inputs
///   objectArplace   computeObjectArplace (query.hpp)        the object's estimate and types, its
///                                                           table's pose and outline, the robot's
///                                                           covariance or particles (and its pose
///                                                           with particles), the arms
///   occupancy       ObstacleGrid (obstacles.hpp)            tables and obstacles (with covariances)
///   repeller        repellerGrid (repeller.hpp)             failures
///   combined        applyObstacles, multiplyInto            objectArplace, occupancy, repeller
///   twoObject       combineTwoObjects (two_objects.hpp)     the pair's two objectArplaces
///   pairCombined    applyObstacles, multiplyInto            twoObject, occupancy, repeller
///   blocked         blockedCells (passability.hpp)          tables and obstacles (mean poses)
///   travelTime      TravelTimePlanner (travel_time.hpp)     blocked, the robot's mean pose
///   utility         evaluateUtilityInto (utility.hpp)       combined (pairCombined), its required
///                                                           yaws, travelTime, the weights
///   planInputs      makePlanObject, makeBothPlaceGrid       objectArplace (twoObject), occupancy,
///                   (plans.hpp)                             repeller
///   plans           evaluatePlans (plans.hpp)               planInputs, blocked, travelTime (the
///                                                           robot's field), the weights, put-down
///
/// So a new obstacle recomputes occupancy, blocked, travel time, the combined grids and the
/// utilities but never resamples an object pose; a robot that only moves recomputes the travel
/// time, the utilities and the plans; a sharper object estimate recomputes that object's ARPlace
/// and what depends on it. Results are bit-identical to running the same pipeline functions on the
/// current scene from scratch (same seed: the Monte-Carlo streams are derived from the scene seed
/// and the object's name, base/random.hpp deriveSeed).
///
/// The world grid is fixed for the whole session (SessionOptions::world, else the scene's
/// `grid.bounds`, else sceneGridGeometry of the initial scene). With the robot outside it, or with
/// SessionOptions::utility off, the travel time is unknown: the places are then the cells of
/// highest probability, no utility is reported and there are no plans.
///
/// Updates only record what changed; `result()` recomputes what is stale and returns the report.
/// Call it after each update to see that update's effect (`lastRecomputed()`), or after a batch
/// of updates that arrived together. Core library: no I/O.

#include "arplace/grid/grid.hpp"
#include "arplace/place/catalog.hpp"
#include "arplace/place/obstacles.hpp"
#include "arplace/place/query.hpp"
#include "arplace/place/repeller.hpp"
#include "arplace/place/scene.hpp"
#include "arplace/place/two_objects.hpp"
#include "arplace/utility/plans.hpp"
#include "arplace/utility/travel_time.hpp"
#include "arplace/utility/utility.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace arplace {

/// Settings of a session.
struct SessionOptions {
  /// The world grid; when empty: the scene's grid.bounds, else sceneGridGeometry(initial scene).
  std::optional<GridGeometry> world;
  bool obstacles = true;            ///< apply p_O (eq. 5.2)
  bool repeller = true;             ///< apply the failures' repellers (eq. 5.6)
  ObstacleOptions obstacleOptions;  ///< robotRadius is taken from the catalog
  RepellerOptions repellerOptions;
  MotionModel motion;               ///< travel time (6.2.3.1)
  EnergyModel energy;               ///< utility (6.2.1)
  /// The two-object place and the plans; off, the session has no pair.
  bool twoObjects = true;
  /// The objects of the two-object place and the plans; empty: the first two objects of the
  /// scene (in scene order), as long as there are at least two.
  std::vector<std::string> pair;
  /// The objects whose own places result() reports (SessionResult::objects, in scene order):
  /// nullopt for every object of the scene, an empty list for none (the pair's ARPlaces are
  /// computed for the two-object place all the same).
  std::optional<std::vector<std::string>> places;
  /// Travel time and utility (eq. 6.1); off, places are the cells of highest probability.
  bool utility = true;
  /// Plans A-E when there is a pair and a put-down place (they need the utility).
  bool plans = true;
  /// Keep the intermediate grids of the ARPlaces (ObjectArplace::layers, Fig. 7.20).
  bool keepLayers = false;
  /// Search the robot's travel time to every state of the world grid, so that the utility and
  /// travel-time grids cover every cell (pictures, maps). Off, the search goes only as far as the
  /// places and plans need (travel_search.hpp): the same places, utilities and plans, bit for bit,
  /// and grids that hold the cells of each place's support (p > 0) reached by the limit its choice
  /// needed (+inf travel time and -inf utility elsewhere).
  bool completeTravel = false;
  /// Worlds of at most this many cells are searched completely all the same: the whole search costs
  /// less than deciding how far to search (the case-study kitchen has 9,000 cells; a search of the
  /// 5 m x 4.5 m kitchen settles about 70,000 states in about 1 ms). 0: only completeTravel does.
  std::size_t completeTravelCells = 40'000;
};

/// How many times each stage was recomputed (see the file comment for the stages).
struct SessionCounters {
  int objectArplaces = 0;  ///< computeObjectArplace calls (one per object)
  int occupancy = 0;       ///< obstacle grids p_O
  int staticMap = 0;       ///< the map's grown occupancy (once per session with a map)
  int repeller = 0;        ///< repeller grids
  int combined = 0;        ///< per-object combined grids p_S * (1 - p_O) * p_R
  int twoObject = 0;       ///< combineTwoObjects calls
  int pairCombined = 0;    ///< p12 * (1 - p_O) * p_R
  int blocked = 0;         ///< passability masks
  int travelTime = 0;      ///< Dijkstra runs from the robot's pose
  int utility = 0;         ///< utility grids and choices (one per object, one for the pair)
  int planInputs = 0;      ///< makePlanObject / makeBothPlaceGrid calls
  int plans = 0;           ///< plan evaluations (A-E)
  /// Every field added.
  SessionCounters& operator+=(const SessionCounters& o);
  /// Sum of all fields.
  int total() const;
  bool operator==(const SessionCounters&) const = default;
};

/// The best place of one object.
struct SessionObjectPlace {
  std::string object;
  /// The chosen cell with its source: byUtility's cell when the travel time is known, else the
  /// cell of highest combined probability (ties to the deepest inside a plateau).
  BestPlace best;
  PlaceChoice byUtility;       ///< (x_u*, y_u*), u*, p, travel time (utility.hpp); not found
                               ///< when the travel time is unknown
  PlaceChoice byProbability;   ///< (x_p*, y_p*) with its utility; not found likewise
  ArplaceSource source;        ///< type, grasp, arm, edge of the grasp at `best` (if found)
  double pMax = 0.0;           ///< highest combined probability
  double basicMax = 0.0;       ///< highest p_S before obstacles and repeller
};

/// The best place for grasping both objects of the pair at once (eq. 5.4).
struct SessionPairPlace {
  std::string first, second;
  /// The chosen cell (byUtility's, or the highest p12 when the travel time is unknown): its
  /// scheme, both sources and both factors.
  TwoObjectBest best;
  PlaceChoice byUtility;       ///< over p12 * (1 - p_O) * p_R
  PlaceChoice byProbability;
  GraspScheme scheme = GraspScheme::None;  ///< at `best`
  ArplaceSource firstSource, secondSource; ///< at `best`
  double pFirst = 0.0;         ///< the first object's factor at `best` (its arm and direction)
  double pSecond = 0.0;
  double pMax = 0.0;           ///< highest p12 * (1 - p_O) * p_R
  double basicMax = 0.0;       ///< highest p12 before obstacles and repeller
  /// The highest probability of grasping each object alone (after obstacles and repeller): p12
  /// never exceeds them.
  double firstAloneMax = 0.0, secondAloneMax = 0.0;
};

/// What the session reports after an update.
struct SessionResult {
  std::vector<SessionObjectPlace> objects;  ///< scene order
  std::optional<SessionPairPlace> pair;     ///< with at least two objects
  /// Plans A-E for the pair (utility/plans.hpp evaluatePlans), with two objects and a put-down
  /// place; `plans->best` is the plan to follow, `plans->byThreshold` the rule of 5.6.3.3.
  std::optional<TwoObjectPlans> plans;
  SessionCounters recomputed;               ///< what this refresh recomputed
  /// Travel-time search states settled by this refresh: the robot's search and the plans'.
  std::size_t statesSettled = 0;
  double refreshMs = 0.0;                   ///< wall clock of this refresh [ms]
  /// Wall clock per stage of this refresh [ms]: "arplaces", "obstacles" (occupancy and the
  /// combined grids), "repeller", "two_objects", "travel_time" (passability and Dijkstra),
  /// "utility", "plans" (plan inputs and evaluatePlans); 0 for stages that were not recomputed.
  std::map<std::string, double> stageMs;
};

/// A belief that is updated incrementally (see the file comment). Value semantics are not needed:
/// one session per robot; it is movable, not copyable.
class Session {
 public:
  /// Starts a session on `scene` (validated with validateScene) and `catalog` (copied).
  /// @throws InvalidInput for an invalid scene, a type without a model, unknown objects in
  ///         options.pair or options.places
  Session(Scene scene, ModelCatalog catalog, SessionOptions options = {});
  ~Session();
  Session(Session&&) noexcept;
  Session& operator=(Session&&) noexcept;
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // ---- updates (each validates its input and throws InvalidInput naming the field) ----

  /// The robot moved: new mean pose, same uncertainty. Stale: travel time, utilities (and the
  /// ARPlaces only when the robot is localised by particles, whose offsets are relative to the
  /// mean). @throws InvalidInput for a non-finite pose
  void moveRobot(const Pose2& pose);
  /// A new robot estimate. A changed covariance or particle set makes every ARPlace stale (the
  /// localisation conditioning, 4.2.2.3); a changed mean pose the travel time.
  void setRobotEstimate(const RobotEstimate& robot);
  /// A new pose estimate of an object (world position, yaw or nullopt, covariance x, y, yaw).
  /// @throws InvalidInput for an unknown object or a bad estimate (field "objects.NAME...")
  void setObjectEstimate(const std::string& name, const Vector2& position, std::optional<double> yaw,
                         const Matrix3& covariance);
  /// A new type belief of an object (sums to 1).
  void setObjectTypes(const std::string& name, std::vector<std::pair<std::string, double>> types);
  /// A newly detected object. @throws InvalidInput for a duplicate name or unknown table
  void addObject(const SceneObject& object);
  /// @throws InvalidInput for an unknown object
  void removeObject(const std::string& name);
  /// A newly detected obstacle. @throws InvalidInput for a duplicate name or a bad rectangle
  void addObstacle(const Obstacle& obstacle);
  /// @throws InvalidInput for an unknown obstacle
  void removeObstacle(const std::string& name);
  /// An obstacle's new pose estimate (covariance kept when nullopt).
  void moveObstacle(const std::string& name, const Pose2& pose, std::optional<Matrix2> covariance = std::nullopt);
  /// A new estimate of a table (matched by name). When only its covariance changes, only the
  /// obstacle grid is stale; a new pose or outline also makes the ARPlaces of its objects and the
  /// passability stale. @throws InvalidInput for an unknown table or a bad one
  void setTable(const Table& table);
  /// A grasp failed from `place` (world [m]): a repeller (5.8).
  void recordFailure(const Vector2& place);
  /// Forgets all failures.
  void clearFailures();
  /// New task weights. A change of the arms makes every ARPlace stale, other fields only the
  /// utilities and plans.
  void setWeights(const TaskWeights& weights);
  /// The put-down place of the plans (e.g. a dishwasher), or none.
  void setPutDown(std::optional<Pose2> pose);
  /// Brings the session to the belief `next` (for example the next scene file of a timeline) by
  /// the updates above, found by comparing it with the current belief field by field: robot
  /// (moveRobot or setRobotEstimate), tables (setTable), obstacles and objects by name (added,
  /// removed, moved, new estimate or type belief), failures, weights and put-down place. The order
  /// of objects and obstacles becomes that of `next`. The grid, samples (seed), models and the set
  /// of tables must not change (a session keeps them).
  /// @throws InvalidInput, before changing anything, for an invalid `next` or one that changes what
  ///         a session keeps
  void applyScene(const Scene& next);

  /// Marks every stage of the belief stale and forgets the plans' travel-time searches: the next
  /// result() recomputes everything a belief can change (a full step with warm buffers, e.g. for
  /// benchmarks or after the models changed on disk). The map's grown occupancy is kept: it
  /// depends only on the map and the robot radius, which a session keeps.
  void invalidateAll();

  // ---- results ----

  /// Recomputes what the updates since the last call made stale and returns the report.
  const SessionResult& result();
  /// Counters of the last result() call.
  const SessionCounters& lastRecomputed() const;
  /// Counters since construction (including the first, full computation).
  const SessionCounters& totalRecomputed() const;

  /// The current belief.
  const Scene& scene() const;
  const ModelCatalog& catalog() const;
  const SessionOptions& options() const;
  /// The world grid.
  const GridGeometry& world() const;

  // Grids of the last result() (valid until the next update + result()).
  /// @throws InvalidInput for an unknown object
  const ObjectArplace& objectArplace(const std::string& name) const;
  /// p_S * (1 - p_O) * p_R of the object.
  const Grid& combined(const std::string& name) const;
  /// Utility-based ARPlace of the object (the parts of evaluatePlaceUtility for it; every cell with
  /// SessionOptions::completeTravel, else the cells the search reached, see there).
  const Grid& utility(const std::string& name) const;
  /// Travel time to each cell with the yaw its grasp needs [s] (empty when unknown; the cells of
  /// utility()).
  const Grid& travelSeconds(const std::string& name) const;
  /// The two objects of the pair (empty when the scene has fewer than two).
  const std::vector<std::string>& pairObjects() const;
  /// @throws PreconditionError without a pair
  const TwoObjectArplace& twoObject() const;
  const Grid& pairCombined() const;
  const Grid& pairUtility() const;
  /// Travel time to each cell of the two-object place with its required yaw [s] (empty when unknown).
  const Grid& pairTravelSeconds() const;
  /// Required yaw of each cell of the two-object place (NaN where p12 = 0).
  const Grid& pairRequiredYaw() const;
  const Grid& occupancy() const;      ///< p_O
  const Grid& repellerFactor() const; ///< p_R (1 everywhere without failures)
  const Grid& blocked() const;        ///< passability mask
  /// The robot's travel-time field as far as it is searched (complete with
  /// SessionOptions::completeTravel, TravelTimeField::exactUpTo); nullptr when the travel time is
  /// unknown.
  const TravelTimeField* travelField() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

/// The required final yaw of each cell of a two-object ARPlace: its best product's facing
/// direction, NaN where the scheme is None (p12 = 0).
Grid twoObjectRequiredYaw(const TwoObjectArplace& two);

}  // namespace arplace
