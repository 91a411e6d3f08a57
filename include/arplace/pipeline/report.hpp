#pragma once
/// @file report.hpp
/// The answer to a one-shot query as the command line and services report it (docs/design.md §6
/// `query --json`): the ARPlace of one object or the two-object ARPlace, x (1 - obstacle
/// probability), x repeller, utility (eq. 6.1: travel time, energy), best place, plans for two
/// objects (7.5.2), diagnosis. The computation is the session's (session.hpp).

#include "arplace/grid/grid.hpp"
#include "arplace/place/diagnosis.hpp"
#include "arplace/place/obstacles.hpp"
#include "arplace/place/query.hpp"
#include "arplace/place/repeller.hpp"
#include "arplace/place/two_objects.hpp"
#include "arplace/utility/plans.hpp"
#include "arplace/utility/travel_time.hpp"
#include "arplace/utility/utility.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace arplace {

/// One object's part of a two-object answer.
struct TwoObjectPart {
  std::string object;
  ArplaceSource source;   ///< type, grasp, arm, table and edge of its grasp from the best place
  double p = 0.0;         ///< its factor p_obj^arm at the best place (eq. 5.4)
  double pSingleMax = 0.0;///< the highest probability of grasping it alone (after obstacles and repeller)
};

/// Obstacles at the answer (5.5).
struct ObstacleReport {
  int shapes = 0;                ///< tables + obstacles, each grown by the robot's radius
  double robotRadius = 0.0;      ///< [m]
  double occupiedAtBest = 0.0;   ///< p_O at the best cell
  double basicAtBest = 0.0;      ///< p_S (or p12) at the best cell before obstacles and repeller
  double basicMax = 0.0;         ///< highest p_S (or p12) before obstacles and repeller
};

/// Repellers at the answer (5.8).
struct RepellerReport {
  double radius = 0.0;               ///< [m]
  std::vector<Vector2> failures;     ///< world [m]
  double factorAtBest = 1.0;         ///< p_R at the best cell
};

struct QueryReport {
  std::string object;               ///< the object's name; "A,B" for two objects
  std::vector<std::string> objects; ///< the queried objects (one or two)
  /// The cell of highest utility (x_u*, y_u*; eq. 6.3) with its source. With w_time = w_energy = 0
  /// it is the cell of highest probability (bestByUtility breaks ties by p, then travel time, then
  /// row-major order, exactly as bestByProbability does) unless that cell is unreachable.
  BestPlace best;
  double pMax = 0.0;                ///< highest probability on the grid
  std::optional<double> utility;    ///< u* of the best cell [s]; empty when it cannot be computed
  std::string utilityNote;          ///< why utility is empty (empty otherwise)
  /// (x_u*, y_u*): utility, p, travel time [s] and energy [J] of the best cell (found = false when
  /// no cell with p > 0 is reachable or utility was not computed).
  PlaceChoice byUtility;
  /// (x_p*, y_p*): the cell of highest p (reachable or not) with its utility, travel time, energy.
  PlaceChoice byProbability;
  TaskWeights weights;              ///< the task weights the utility used
  /// Plans A-E for two objects (AnswerOptions::plans), utility/plans.hpp.
  std::optional<TwoObjectPlans> plans;
  std::string diagnosis = "ok";     ///< ok | reperceive_object | relocalize | task_difficult
  Diagnosis diagnosisDetail;        ///< p* with reduced uncertainties
  std::string scheme;               ///< RL / LR for two objects, empty otherwise
  std::vector<TwoObjectPart> parts; ///< two objects: one entry per object, in query order
  ObstacleReport obstacles;
  RepellerReport repeller;
  std::map<std::string, double> timingMs;
  GridGeometry grid;
  int edgesComputed = 0;
};

/// Settings of answerQuery.
struct AnswerOptions {
  bool keepLayers = false;         ///< fill QueryAnswer::layers (the chain of Fig. 7.20)
  bool diagnose = true;            ///< run the diagnosis (it recomputes the query up to twice)
  bool obstacles = true;           ///< apply p_O (eq. 5.2)
  bool repeller = true;            ///< apply the scene's failures (eq. 5.6)
  ObstacleOptions obstacleOptions; ///< robotRadius is taken from the catalog
  RepellerOptions repellerOptions;
  DiagnosisOptions diagnosisOptions;
  /// Compute the utility-based ARPlace (eq. 6.1): travel time from the robot's mean pose with
  /// `motion`, energy with `energy`. Off (or with the robot's pose outside the grid, when travel
  /// time is undefined) best is the cell of highest probability and utility = p * w_success is
  /// reported only while w_time = w_energy = 0.
  bool utility = true;
  MotionModel motion;
  EnergyModel energy;
  /// Evaluate plans A-E (two objects only; needs the scene's put_down and `utility`).
  bool plans = false;
  /// Search the travel time to every cell (SessionOptions::completeTravel): QueryAnswer::utility
  /// and travelSeconds then cover the whole grid, as pictures and maps need; off, they hold the
  /// cells the search reached. The report is the same either way.
  bool completeTravel = false;
};

/// A query's report and its grids.
struct QueryAnswer {
  QueryReport report;
  Grid probability;           ///< the final grid (combined with obstacles and repeller)
  Grid basic;                 ///< before obstacles and repeller: p_S, or p12 for two objects
  Grid occupancy;             ///< p_O
  Grid utility;               ///< eq. 6.1 per cell [s], -inf where p = 0 or unreachable (empty without utility;
                              ///< AnswerOptions::completeTravel says which cells it holds)
  Grid travelSeconds;         ///< travel time to each cell with the yaw its grasp needs [s] (+inf unreachable)
  std::vector<Layer> layers;  ///< intermediate grids in pipeline order (keepLayers)
};

/// Answers a query for one object or two (`objects` names one or two objects of the scene) on the
/// cells of `world`: the first result of a new Session (session.hpp) that holds only those
/// objects (the one as its place, the two as its pair), in the form of the command line's report.
/// Per object the ARPlace, for two objects the two-object place, times 1 - p_O, times the
/// repeller, the utility-based ARPlace with the best cell by utility and by probability, with two
/// objects and AnswerOptions::plans the plans A-E, and the diagnosis (diagnosis.hpp, which
/// recomputes the same stages on scenes with reduced uncertainties). Timings in report.timingMs
/// [ms]: the ARPlaces' steps (query.hpp), "arplace", "obstacles", "repeller", "two_objects",
/// "travel_time" (mask and Dijkstra), "utility", "plans", "overall" (all of them) and "diagnosis".
/// @throws InvalidInput for an invalid scene (validateScene), an unknown or repeated object name,
///         plans with one object or without the scene's put_down (field "put_down"), or as the
///         stages throw
QueryAnswer answerQuery(const Scene& scene, const ModelCatalog& catalog, const std::vector<std::string>& objects,
                        const GridGeometry& world, const AnswerOptions& options = {});

}  // namespace arplace
