#include "arplace/utility/utility.hpp"

#include "arplace/error.hpp"
#include "arplace/utility/passability.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace arplace {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void checkEnergy(double v, std::string_view source, const char* field, bool strictlyPositive) {
  if (!std::isfinite(v) || v < 0.0 || (strictlyPositive && v == 0.0))
    throw InvalidInput(source, field,
                       std::string(strictlyPositive ? "must be finite and > 0" : "must be finite and >= 0") +
                           ", got " + std::to_string(v));
}

void requireWeights(const TaskWeights& w) {
  ARPLACE_REQUIRE(std::isfinite(w.wSuccess) && w.wSuccess >= 0.0, "w_success must be finite and >= 0");
  ARPLACE_REQUIRE(std::isfinite(w.wTime) && w.wTime >= 0.0, "w_time must be finite and >= 0");
  ARPLACE_REQUIRE(std::isfinite(w.wEnergy) && w.wEnergy >= 0.0, "w_energy must be finite and >= 0");
}

double utilityUnchecked(double p, double seconds, double joules, const TaskWeights& w, double chargeWatts) {
  if (!(p > 0.0) || !(seconds < kInf)) return -kInf;
  double u = p * w.wSuccess;
  if (w.wTime != 0.0) u -= w.wTime * seconds;
  if (w.wEnergy != 0.0) {
    if (!(joules < kInf)) return -kInf;
    u -= w.wEnergy * joules / chargeWatts;
  }
  return u;
}

PlaceChoice describe(int ix, int iy, const Grid& utility, const Grid& probability, const Grid& seconds,
                     const Grid* joules, const Grid* requiredYaw) {
  PlaceChoice c;
  c.found = true;
  c.ix = ix;
  c.iy = iy;
  const Vector2 centre = utility.geometry().cellCentre(ix, iy);
  c.x = centre.x();
  c.y = centre.y();
  c.yaw = requiredYaw != nullptr ? requiredYaw->at(ix, iy) : std::numeric_limits<double>::quiet_NaN();
  c.utility = utility.at(ix, iy);
  c.p = probability.at(ix, iy);
  c.seconds = seconds.at(ix, iy);
  c.joules = joules != nullptr ? joules->at(ix, iy) : std::numeric_limits<double>::quiet_NaN();
  return c;
}

void requireSame(const Grid& a, const Grid& b, const char* what) {
  ARPLACE_REQUIRE(a.geometry() == b.geometry(), what);
}

void requireInputs(const Grid& utility, const Grid& probability, const Grid& seconds, const Grid* joules,
                   const Grid* requiredYaw) {
  requireSame(utility, probability, "utility and probability grids must have the same geometry");
  requireSame(utility, seconds, "utility and travel-time grids must have the same geometry");
  if (joules != nullptr) requireSame(utility, *joules, "utility and energy grids must have the same geometry");
  if (requiredYaw != nullptr) requireSame(utility, *requiredYaw, "utility and yaw grids must have the same geometry");
}

}  // namespace

void validateEnergyModel(const EnergyModel& model, std::string_view source) {
  checkEnergy(model.joulesPerMetre, source, "energy.joules_per_metre", false);
  checkEnergy(model.joulesPerRadian, source, "energy.joules_per_radian", false);
  checkEnergy(model.graspJoules, source, "energy.grasp_joules", false);
  checkEnergy(model.chargeWatts, source, "energy.charge_watts", true);
}

double placeEnergy(const TravelCost& cost, const EnergyModel& model) {
  if (!cost.reachable()) return kInf;
  return model.joulesPerMetre * cost.metres + model.joulesPerRadian * cost.radians + model.graspJoules;
}

Grid energyGrid(const TravelCostGrids& costs, const EnergyModel& model) {
  requireSame(costs.seconds, costs.metres, "travel-cost grids must have the same geometry");
  requireSame(costs.seconds, costs.radians, "travel-cost grids must have the same geometry");
  Grid out(costs.seconds.geometry(), 0.0f);
  const std::span<const float> t = costs.seconds.data();
  const std::span<const float> m = costs.metres.data();
  const std::span<const float> rad = costs.radians.data();
  std::span<float> e = out.data();
  for (std::size_t i = 0; i < e.size(); ++i)
    e[i] = static_cast<float>(placeEnergy(TravelCost{t[i], m[i], rad[i]}, model));
  return out;
}

double cellUtility(double p, double seconds, double joules, const TaskWeights& weights, const EnergyModel& energy) {
  requireWeights(weights);
  ARPLACE_REQUIRE(!(p > 1.0), "probability must be <= 1");
  ARPLACE_REQUIRE(weights.wEnergy == 0.0 || (std::isfinite(energy.chargeWatts) && energy.chargeWatts > 0.0),
                  "charge power must be > 0 when w_energy > 0");
  return utilityUnchecked(p, seconds, joules, weights, energy.chargeWatts);
}

Grid utilityGrid(const Grid& probability, const Grid& seconds, const Grid* joules, const TaskWeights& weights,
                 const EnergyModel& energy) {
  requireWeights(weights);
  requireSame(probability, seconds, "probability and travel-time grids must have the same geometry");
  ARPLACE_REQUIRE(weights.wEnergy == 0.0 || joules != nullptr, "an energy grid is needed when w_energy > 0");
  ARPLACE_REQUIRE(weights.wEnergy == 0.0 || (std::isfinite(energy.chargeWatts) && energy.chargeWatts > 0.0),
                  "charge power must be > 0 when w_energy > 0");
  if (joules != nullptr) requireSame(probability, *joules, "probability and energy grids must have the same geometry");
  Grid out(probability.geometry(), 0.0f);
  const std::span<const float> p = probability.data();
  const std::span<const float> t = seconds.data();
  std::span<float> u = out.data();
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double e = joules != nullptr ? joules->data()[i] : std::numeric_limits<double>::quiet_NaN();
    u[i] = static_cast<float>(utilityUnchecked(p[i], t[i], e, weights, energy.chargeWatts));
  }
  return out;
}

PlaceChoice bestByUtility(const Grid& utility, const Grid& probability, const Grid& seconds, const Grid* joules,
                          const Grid* requiredYaw) {
  requireInputs(utility, probability, seconds, joules, requiredYaw);
  int bx = -1, by = -1;
  float bu = 0.0f, bp = 0.0f, bt = 0.0f;
  for (int iy = 0; iy < utility.height(); ++iy) {
    for (int ix = 0; ix < utility.width(); ++ix) {
      const float u = utility.at(ix, iy);
      if (!std::isfinite(u)) continue;
      const float p = probability.at(ix, iy);
      const float t = seconds.at(ix, iy);
      const bool better = bx < 0 || u > bu || (u == bu && (p > bp || (p == bp && t < bt)));
      if (better) {
        bx = ix;
        by = iy;
        bu = u;
        bp = p;
        bt = t;
      }
    }
  }
  if (bx < 0) return {};
  return describe(bx, by, utility, probability, seconds, joules, requiredYaw);
}

PlaceChoice bestByUtilityFrom(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                              const TaskWeights& weights, const EnergyModel& energy) {
  requireWeights(weights);
  requireSame(probability, requiredYaw, "probability and required-yaw grids must have the same geometry");
  ARPLACE_REQUIRE(field.geometry() == probability.geometry(), "travel-time field and probability grid must match");
  ARPLACE_REQUIRE(weights.wEnergy == 0.0 || (std::isfinite(energy.chargeWatts) && energy.chargeWatts > 0.0),
                  "charge power must be > 0 when w_energy > 0");
  // The same float roundings as costGridsInto, energyGrid and utilityGrid, the same order and
  // ties as bestByUtility; cells with p <= 0 have u = -inf there and are skipped here.
  PlaceChoice best;
  float bu = 0.0f, bp = 0.0f, bt = 0.0f;
  for (int iy = 0; iy < probability.height(); ++iy) {
    for (int ix = 0; ix < probability.width(); ++ix) {
      const float p = probability.at(ix, iy);
      if (!(p > 0.0f)) continue;
      const float yaw = requiredYaw.at(ix, iy);
      ARPLACE_REQUIRE(!std::isinf(yaw), "required yaw must be finite or NaN");
      const TravelCost c = std::isnan(yaw) ? field.costAnyYaw(ix, iy) : field.costTo(ix, iy, yaw);
      const float t = static_cast<float>(c.seconds);
      const TravelCost rounded{t, static_cast<float>(c.metres), static_cast<float>(c.radians)};
      const float e = static_cast<float>(placeEnergy(rounded, energy));
      const float u = static_cast<float>(utilityUnchecked(p, t, e, weights, energy.chargeWatts));
      if (!std::isfinite(u)) continue;
      const bool better = !best.found || u > bu || (u == bu && (p > bp || (p == bp && t < bt)));
      if (!better) continue;
      bu = u;
      bp = p;
      bt = t;
      const Vector2 centre = probability.geometry().cellCentre(ix, iy);
      best.found = true;
      best.ix = ix;
      best.iy = iy;
      best.x = centre.x();
      best.y = centre.y();
      best.yaw = yaw;
      best.utility = u;
      best.p = p;
      best.seconds = t;
      best.joules = e;
    }
  }
  return best;
}

PlaceChoice bestByProbability(const Grid& utility, const Grid& probability, const Grid& seconds,
                              const Grid* joules, const Grid* requiredYaw) {
  requireInputs(utility, probability, seconds, joules, requiredYaw);
  int bx = -1, by = -1;
  float bp = 0.0f, bt = 0.0f;
  for (int iy = 0; iy < probability.height(); ++iy) {
    for (int ix = 0; ix < probability.width(); ++ix) {
      const float p = probability.at(ix, iy);
      if (!(p > 0.0f)) continue;
      const float t = seconds.at(ix, iy);
      if (bx < 0 || p > bp || (p == bp && t < bt)) {
        bx = ix;
        by = iy;
        bp = p;
        bt = t;
      }
    }
  }
  if (bx < 0) return {};
  return describe(bx, by, utility, probability, seconds, joules, requiredYaw);
}

Grid requiredYawGrid(const ObjectArplace& arplace) {
  const GridGeometry& g = arplace.probability.geometry();
  ARPLACE_REQUIRE(arplace.label.size() == g.cellCount(), "ARPlace labels must have one entry per cell");
  Grid out(g, std::numeric_limits<float>::quiet_NaN());
  std::span<float> yaw = out.data();
  for (std::size_t i = 0; i < yaw.size(); ++i) {
    const int label = arplace.label[i];
    if (label < 0) continue;
    ARPLACE_REQUIRE(static_cast<std::size_t>(label) < arplace.sources.size(), "ARPlace label out of range");
    yaw[i] = static_cast<float>(arplace.sources[static_cast<std::size_t>(label)].yaw);
  }
  return out;
}

PlaceUtility evaluatePlaceUtility(const Scene& scene, double robotRadius, const Grid& probability,
                                  const Grid& requiredYaw, const MotionModel& motion, const EnergyModel& energy) {
  requireSame(probability, requiredYaw, "probability and required-yaw grids must have the same geometry");
  validateEnergyModel(energy);
  requireWeights(scene.task);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PlaceUtility out;
  out.blocked = blockedCells(scene, probability.geometry(), robotRadius);
  TravelTimePlanner planner;
  planner.compute(out.blocked, scene.robot.pose, motion, out.field);
  const auto t1 = Clock::now();
  out.field.costGridsInto(requiredYaw, out.costs);
  out.joules = energyGrid(out.costs, energy);
  out.utility = utilityGrid(probability, out.costs.seconds, &out.joules, scene.task, energy);
  out.byUtility = bestByUtility(out.utility, probability, out.costs.seconds, &out.joules, &requiredYaw);
  out.byProbability = bestByProbability(out.utility, probability, out.costs.seconds, &out.joules, &requiredYaw);
  const auto t2 = Clock::now();
  out.travelMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.utilityMs = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return out;
}

}  // namespace arplace
