#pragma once
/// @file diagnosis.hpp
/// What a high-level planner can read from an ARPlace (dissertation 4.4.1, Fig. 4.27): when the
/// best probability is low, would more perception of the object help, relocalisation, or neither?
///
/// Rule (decided by recomputation, not by thresholds on sigmas): with p* the best probability of
/// the query, if p* >= okThreshold the verdict is `ok`. Otherwise the ARPlace is recomputed twice with
/// the same seed: once with the object's pose standard deviations multiplied by `reduction` (its
/// covariance by reduction^2), once with the robot's. The gains g_obj = p*_obj - p* and
/// g_rob = p*_rob - p* say what better estimates would buy. If max(g_obj, g_rob) < minGain the
/// uncertainties are not what makes the task hard: `task_difficult` (abort or ask for help).
/// Otherwise the larger gain decides: `reperceive_object` or `relocalize`.

#include "arplace/place/query.hpp"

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
  double pObjectReduced = 0.0;  ///< p* with the object's uncertainty reduced (when recomputed)
  double pRobotReduced = 0.0;   ///< p* with the robot's uncertainty reduced (when recomputed)
};

/// Diagnoses the ARPlace of `object` whose best probability is `pStar`.
Diagnosis diagnose(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                   const GridGeometry& world, double pStar, const DiagnosisOptions& options = {});

}  // namespace arplace
