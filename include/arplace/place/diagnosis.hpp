#pragma once
/// @file diagnosis.hpp
/// What a high-level planner can read from an ARPlace (dissertation 4.4.1, Fig. 4.27): when the
/// best probability is low, would more perception of the object help, relocalisation, or neither?
///
/// Rule (decided by recomputation, not by thresholds on sigmas): with p* the best probability of
/// the query, if p* >= okThreshold the verdict is `ok`. Otherwise the query is recomputed twice with
/// the same seed and the same refinements (obstacles, repeller, two objects): once with the
/// queried objects' pose standard deviations multiplied by `reduction` (their covariances by
/// reduction^2), once with the robot's (covariance scaled, particles shrunk towards the pose
/// estimate). The gains g_obj = p*_obj - p* and g_rob = p*_rob - p* say what better estimates would
/// buy. If max(g_obj, g_rob) < minGain the uncertainties are not what makes the task hard:
/// `task_difficult` (abort or ask for help) -- this also covers a place blocked by obstacles or a
/// repeller, which no perception removes. Otherwise the larger gain decides: `reperceive_object`
/// or `relocalize` (ties go to `reperceive_object`). Obstacle and table pose uncertainties are kept
/// as they are.
///
/// Why recomputation and not sigma thresholds: whether a sigma is "large" depends on the task. For
/// Fig. 4.27 left (sigma_obj = 0.16 m) halving the object's sigma raises p* and halving the
/// robot's hardly does; in the centre (sigma_rob = 0.30 m) it is the other way round; on the right
/// (dx_obj = 0.60 m, small sigmas) neither helps. The recomputation reads exactly that off the
/// models instead of guessing it from the sigmas.

#include "arplace/place/query.hpp"

#include <functional>
#include <span>
#include <string>

namespace arplace {

struct DiagnosisOptions {
  double okThreshold = 0.5;  ///< p* at or above which nothing needs doing
  double reduction = 0.5;    ///< factor on the standard deviations for the what-if recomputations
  double minGain = 0.1;      ///< smallest gain in p* that makes better perception worthwhile
};

struct Diagnosis {
  std::string verdict = "ok";  ///< ok | reperceive_object | relocalize | task_difficult
  double pStar = 0.0;
  double pObjectReduced = 0.0;  ///< p* with the object's uncertainty reduced (= pStar when not recomputed)
  double pRobotReduced = 0.0;   ///< p* with the robot's uncertainty reduced (= pStar when not recomputed)
  bool recomputed = false;      ///< false when p* >= okThreshold
};

/// p* of a query for a (modified) scene: the caller's whole pipeline.
using BestProbabilityFunction = std::function<double(const Scene&)>;

/// The scene with the named objects' covariances scaled by factor^2.
Scene withObjectUncertaintyScaled(const Scene& scene, std::span<const std::string> objects, double factor);
/// The scene with the robot's covariance scaled by factor^2 and its particles shrunk towards the
/// pose estimate by `factor`.
Scene withRobotUncertaintyScaled(const Scene& scene, double factor);

/// Diagnoses a query over `objects` whose best probability is `pStar`, recomputing it with
/// `bestProbability` (the rule above).
/// @throws PreconditionError for reduction outside (0, 1)
Diagnosis diagnose(const Scene& scene, std::span<const std::string> objects, double pStar,
                   const BestProbabilityFunction& bestProbability, const DiagnosisOptions& options = {});

/// Diagnoses the plain ARPlace of `object` (computeObjectArplace, without obstacles or repeller)
/// whose best probability is `pStar`.
Diagnosis diagnose(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                   const GridGeometry& world, double pStar, const DiagnosisOptions& options = {});

}  // namespace arplace
