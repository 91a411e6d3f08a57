#include "arplace/place/diagnosis.hpp"

#include <algorithm>

namespace arplace {
namespace {

double bestProbability(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                       const GridGeometry& world) {
  const ObjectArplace a = computeObjectArplace(scene, catalog, object, world);
  return std::max(0.0f, argmax(a.probability).value);
}

}  // namespace

Diagnosis diagnose(const Scene& scene, const ModelCatalog& catalog, const SceneObject& object,
                   const GridGeometry& world, double pStar, const DiagnosisOptions& options) {
  Diagnosis d;
  d.pStar = pStar;
  d.pObjectReduced = d.pRobotReduced = pStar;
  if (pStar >= options.okThreshold) return d;
  const double f2 = options.reduction * options.reduction;

  SceneObject sharper = object;
  sharper.covariance *= f2;
  d.pObjectReduced = bestProbability(scene, catalog, sharper, world);

  Scene relocalized = scene;
  relocalized.robot.covariance *= f2;
  // A particle set shrinks towards the pose estimate.
  for (Particle& p : relocalized.robot.particles)
    p.position = scene.robot.pose.translation() + options.reduction * (p.position - scene.robot.pose.translation());
  d.pRobotReduced = bestProbability(relocalized, catalog, object, world);

  const double gainObject = d.pObjectReduced - pStar;
  const double gainRobot = d.pRobotReduced - pStar;
  if (std::max(gainObject, gainRobot) < options.minGain)
    d.verdict = "task_difficult";
  else
    d.verdict = gainObject >= gainRobot ? "reperceive_object" : "relocalize";
  return d;
}

}  // namespace arplace
