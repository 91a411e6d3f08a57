#include "arplace/utility/utility.hpp"

#include "arplace/base/error.hpp"
#include "arplace/utility/passability.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace arplace {
namespace {


void checkEnergy(double v, std::string_view source, const char* field, bool strictlyPositive) {
  if (!std::isfinite(v) || v < 0.0 || (strictlyPositive && v == 0.0))
    throw InvalidInput(source, field,
                       std::string(strictlyPositive ? "must be finite and > 0" : "must be finite and >= 0") +
                           ", got " + std::to_string(v));
}

// The weights' range of SceneLimits: every utility of a valid input is then finite in double and
// in the float grids (|u| < 1e6 + 1e6 * any travel time).
void requireWeights(const TaskWeights& w) {
  constexpr double kMax = SceneLimits::maxWeight;
  ARPLACE_REQUIRE(w.wSuccess >= 0.0 && w.wSuccess <= kMax, "w_success must be in [0, SceneLimits::maxWeight]");
  ARPLACE_REQUIRE(w.wTime >= 0.0 && w.wTime <= kMax, "w_time must be in [0, SceneLimits::maxWeight]");
  ARPLACE_REQUIRE(w.wEnergy >= 0.0 && w.wEnergy <= kMax, "w_energy must be in [0, SceneLimits::maxWeight]");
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

// A cell that ties with the best so far on the selector's keys, with its travel time.
struct Tied {
  std::size_t index;
  float seconds;
};

// The ties of the selectors below: the cell deepest inside {p >= level} (argmaxDeepest's rule,
// grid.hpp: the most room for a robot that misses the cell a little), then the shorter drive, then
// row-major order (`tied` is in row-major order).
std::size_t breakTies(const Grid& probability, float level, const std::vector<Tied>& tied) {
  if (tied.size() == 1) return tied.front().index;
  const std::vector<float> depth = depthInside(probability, level);
  std::size_t best = 0;
  for (std::size_t k = 1; k < tied.size(); ++k) {
    const float d = depth[tied[k].index];
    const float bd = depth[tied[best].index];
    if (d > bd || (d == bd && tied[k].seconds < tied[best].seconds)) best = k;
  }
  return tied[best].index;
}

// The output grids of evaluateUtilityInto and utilityGridsWithin, written one cell at a time in
// the float roundings of costGridsInto, energyGrid and utilityGrid.
struct CellWriter {
  float* seconds;
  float* metres;
  float* radians;
  float* joules;
  float* utility;
  const float* p;
  const TaskWeights& weights;
  const EnergyModel& energy;

  CellWriter(UtilityGrids& out, const Grid& probability, const TaskWeights& w, const EnergyModel& e)
      : seconds(out.costs.seconds.data().data()), metres(out.costs.metres.data().data()),
        radians(out.costs.radians.data().data()), joules(out.joules.data().data()),
        utility(out.utility.data().data()), p(probability.data().data()), weights(w), energy(e) {}

  // Writes cell i with cost c; returns its utility in double (as the choices compare it).
  double write(std::size_t i, const TravelCost& c) const {
    const float t = static_cast<float>(c.seconds);
    seconds[i] = t;
    metres[i] = static_cast<float>(c.metres);
    radians[i] = static_cast<float>(c.radians);
    const float e = static_cast<float>(placeEnergy(TravelCost{t, metres[i], radians[i]}, energy));
    joules[i] = e;
    const double u = utilityUnchecked(p[i], t, e, weights, energy.chargeWatts);
    utility[i] = static_cast<float>(u);
    return u;
  }
};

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

PlaceChoice bestByUtility(const Grid& probability, const Grid& seconds, const Grid* joules, const Grid* requiredYaw,
                          const TaskWeights& weights, const EnergyModel& energy) {
  const Grid utility = utilityGrid(probability, seconds, joules, weights, energy);
  requireInputs(utility, probability, seconds, joules, requiredYaw);
  const std::span<const float> p = probability.data();
  const std::span<const float> t = seconds.data();
  std::vector<Tied> tied;
  double bu = 0.0;
  float bp = 0.0f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double e = joules != nullptr ? joules->data()[i] : std::numeric_limits<double>::quiet_NaN();
    const double u = utilityUnchecked(p[i], t[i], e, weights, energy.chargeWatts);
    if (!std::isfinite(u)) continue;
    if (tied.empty() || u > bu || (u == bu && p[i] > bp)) {
      tied.clear();
      bu = u;
      bp = p[i];
    }
    if (u == bu && p[i] == bp) tied.push_back({i, t[i]});
  }
  if (tied.empty()) return {};
  const std::size_t i = breakTies(probability, bp, tied);
  const int w = utility.width();
  return describe(static_cast<int>(i % w), static_cast<int>(i / w), utility, probability, seconds, joules, requiredYaw);
}

PlaceChoice bestByUtilityFrom(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                              const TaskWeights& weights, const EnergyModel& energy) {
  double unused = 0.0;
  return bestByUtilityWithin(field, probability, requiredYaw, weights, energy, field.exactUpTo(),
                             CellWindow::all(probability.geometry()), unused);
}

PlaceChoice bestByUtilityWithin(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                                const TaskWeights& weights, const EnergyModel& energy, double limit,
                                const CellWindow& window, double& pMaxLater, const TravelTimePlanner* planner) {
  pMaxLater = 0.0;
  ARPLACE_REQUIRE(!(limit > field.exactUpTo()), "the limit must not exceed the field's searched time");
  requireWeights(weights);
  requireSame(probability, requiredYaw, "probability and required-yaw grids must have the same geometry");
  ARPLACE_REQUIRE(field.geometry() == probability.geometry(), "travel-time field and probability grid must match");
  ARPLACE_REQUIRE(weights.wEnergy == 0.0 || (std::isfinite(energy.chargeWatts) && energy.chargeWatts > 0.0),
                  "charge power must be > 0 when w_energy > 0");
  // The same float roundings as costGridsInto, energyGrid and utilityGrid, the same order and
  // ties as bestByUtility; cells with p <= 0 have u = -inf there and are skipped here.
  struct Candidate {
    int ix, iy;
    float yaw, p, t, e;
    double u;
  };
  std::vector<Candidate> candidates;  // the cells that tie on (u, p) with the best so far
  std::vector<Tied> tied;
  double bu = 0.0;
  float bp = 0.0f;
  const int w = probability.width();
  const int ix0 = std::max(0, window.ix0), ix1 = std::min(w, window.ix1);
  const int iy0 = std::max(0, window.iy0), iy1 = std::min(probability.height(), window.iy1);
  FinalTurnsCache turns(field);
  for (int iy = iy0; iy < iy1; ++iy) {
    for (int ix = ix0; ix < ix1; ++ix) {
      const float p = probability.at(ix, iy);
      if (!(p > 0.0f)) continue;
      const float yaw = requiredYaw.at(ix, iy);
      ARPLACE_REQUIRE(!std::isinf(yaw), "required yaw must be finite or NaN");
      const TravelCost c = std::isnan(yaw) ? field.costAnyYaw(ix, iy) : field.costTo(ix, iy, turns(yaw));
      if (!(c.seconds <= limit)) {
        // Not reached by the limit: its cost is an upper bound or +inf, its utility unknown, unless
        // it is blocked (never reached).
        const bool unreachable = planner != nullptr && !(c.seconds < kInf) && planner->blocked(ix, iy) &&
                                 !(field.startCell().x() == ix && field.startCell().y() == iy);
        if (!unreachable) pMaxLater = std::max(pMaxLater, static_cast<double>(p));
        continue;
      }
      const float t = static_cast<float>(c.seconds);
      const TravelCost rounded{t, static_cast<float>(c.metres), static_cast<float>(c.radians)};
      const float e = static_cast<float>(placeEnergy(rounded, energy));
      const double u = utilityUnchecked(p, t, e, weights, energy.chargeWatts);
      if (!std::isfinite(u)) continue;
      if (candidates.empty() || u > bu || (u == bu && p > bp)) {
        candidates.clear();
        tied.clear();
        bu = u;
        bp = p;
      }
      if (u == bu && p == bp) {
        tied.push_back({static_cast<std::size_t>(iy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(ix), t});
        candidates.push_back({ix, iy, yaw, p, t, e, u});
      }
    }
  }
  PlaceChoice best;
  if (candidates.empty()) return best;
  const std::size_t chosen = breakTies(probability, bp, tied);
  const Candidate* c = &candidates.front();
  for (std::size_t k = 0; k < tied.size(); ++k)
    if (tied[k].index == chosen) c = &candidates[k];
  const Vector2 centre = probability.geometry().cellCentre(c->ix, c->iy);
  best.found = true;
  best.ix = c->ix;
  best.iy = c->iy;
  best.x = centre.x();
  best.y = centre.y();
  best.yaw = c->yaw;
  best.utility = static_cast<float>(c->u);  // as the utility grid stores it
  best.p = c->p;
  best.seconds = c->t;
  best.joules = c->e;
  return best;
}

PlaceChoice bestByProbability(const Grid& utility, const Grid& probability, const Grid& seconds,
                              const Grid* joules, const Grid* requiredYaw) {
  requireInputs(utility, probability, seconds, joules, requiredYaw);
  const std::span<const float> p = probability.data();
  const std::span<const float> t = seconds.data();
  std::vector<Tied> tied;
  float bp = 0.0f;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!(p[i] > 0.0f)) continue;
    if (tied.empty() || p[i] > bp) {
      tied.clear();
      bp = p[i];
    }
    if (p[i] == bp) tied.push_back({i, t[i]});
  }
  if (tied.empty()) return {};
  const std::size_t i = breakTies(probability, bp, tied);
  const int w = probability.width();
  return describe(static_cast<int>(i % w), static_cast<int>(i / w), utility, probability, seconds, joules, requiredYaw);
}

void evaluateUtilityInto(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                         const TaskWeights& weights, const EnergyModel& energy, UtilityGrids& out) {
  requireWeights(weights);
  requireSame(probability, requiredYaw, "probability and required-yaw grids must have the same geometry");
  ARPLACE_REQUIRE(field.geometry() == probability.geometry(), "travel-time field and probability grid must match");
  ARPLACE_REQUIRE(weights.wEnergy == 0.0 || (std::isfinite(energy.chargeWatts) && energy.chargeWatts > 0.0),
                  "charge power must be > 0 when w_energy > 0");
  const GridGeometry& g = probability.geometry();
  out.costs.seconds.reset(g);
  out.costs.metres.reset(g);
  out.costs.radians.reset(g);
  out.joules.reset(g);
  out.utility.reset(g);
  out.written = CellWindow::all(g);
  const std::span<const float> p = probability.data();
  const std::span<const float> yaws = requiredYaw.data();
  const CellWriter cell(out, probability, weights, energy);
  // The running ties of bestByUtility (u, then p) and bestByProbability (p), in the same
  // row-major order.
  std::vector<Tied> tiedU, tiedP;
  double bu = 0.0;
  float bup = 0.0f, bp = 0.0f;
  FinalTurnsCache turns(field);
  const int w = g.width;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(ix);
      const float yaw = yaws[i];
      ARPLACE_REQUIRE(!std::isinf(yaw), "required yaw must be finite or NaN");
      const TravelCost c = std::isnan(yaw) ? field.costAnyYaw(ix, iy) : field.costTo(ix, iy, turns(yaw));
      const double u = cell.write(i, c);
      const float t = static_cast<float>(c.seconds);
      if (std::isfinite(u)) {
        if (tiedU.empty() || u > bu || (u == bu && p[i] > bup)) {
          tiedU.clear();
          bu = u;
          bup = p[i];
        }
        if (u == bu && p[i] == bup) tiedU.push_back({i, t});
      }
      if (p[i] > 0.0f) {
        if (tiedP.empty() || p[i] > bp) {
          tiedP.clear();
          bp = p[i];
        }
        if (p[i] == bp) tiedP.push_back({i, t});
      }
    }
  }
  const auto choice = [&](const std::vector<Tied>& tied, float level) {
    if (tied.empty()) return PlaceChoice{};
    const std::size_t i = breakTies(probability, level, tied);
    return describe(static_cast<int>(i % static_cast<std::size_t>(w)), static_cast<int>(i / static_cast<std::size_t>(w)),
                    out.utility, probability, out.costs.seconds, &out.joules, &requiredYaw);
  };
  out.byUtility = choice(tiedU, bup);
  out.byProbability = choice(tiedP, bp);
}

void utilityGridsWithin(const TravelTimeField& field, const Grid& probability, const Grid& requiredYaw,
                        const TaskWeights& weights, const EnergyModel& energy, double limit, const CellWindow& window,
                        UtilityGrids& out) {
  requireWeights(weights);
  requireSame(probability, requiredYaw, "probability and required-yaw grids must have the same geometry");
  ARPLACE_REQUIRE(field.geometry() == probability.geometry(), "travel-time field and probability grid must match");
  ARPLACE_REQUIRE(!(limit > field.exactUpTo()), "the limit must not exceed the field's searched time");
  ARPLACE_REQUIRE(weights.wEnergy == 0.0 || (std::isfinite(energy.chargeWatts) && energy.chargeWatts > 0.0),
                  "charge power must be > 0 when w_energy > 0");
  const GridGeometry& g = probability.geometry();
  const float inf = std::numeric_limits<float>::infinity();
  // Only the cells the last call wrote differ from the fill values (UtilityGrids::written).
  for (Grid* x : {&out.costs.seconds, &out.costs.metres, &out.costs.radians, &out.joules})
    refill(*x, g, inf, out.written);
  refill(out.utility, g, -inf, out.written);
  out.written = window;
  const std::span<const float> yaws = requiredYaw.data();
  const CellWriter cell(out, probability, weights, energy);
  FinalTurnsCache turns(field);
  const std::size_t w = static_cast<std::size_t>(g.width);
  forEachCellIn(g, window, [&](std::size_t i) {
    const int ix = static_cast<int>(i % w), iy = static_cast<int>(i / w);
    const float yaw = yaws[i];
    ARPLACE_REQUIRE(!std::isinf(yaw), "required yaw must be finite or NaN");
    const TravelCost c = std::isnan(yaw) ? field.costAnyYaw(ix, iy) : field.costTo(ix, iy, turns(yaw));
    if (c.seconds <= limit) cell.write(i, c);
  });
}

void requiredYawGridInto(const ObjectArplace& arplace, Grid& out, CellWindow& written) {
  const GridGeometry& g = arplace.probability.geometry();
  ARPLACE_REQUIRE(arplace.label.size() == g.cellCount(), "ARPlace labels must have one entry per cell");
  refill(out, g, std::numeric_limits<float>::quiet_NaN(), written);
  written = arplace.window();
  float* const yaw = out.data().data();
  forEachCellIn(g, written, [&](std::size_t i) {
    const int label = arplace.label[i];
    if (label < 0) return;
    ARPLACE_REQUIRE(static_cast<std::size_t>(label) < arplace.sources.size(), "ARPlace label out of range");
    yaw[i] = static_cast<float>(arplace.sources[static_cast<std::size_t>(label)].yaw);
  });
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
  UtilityGrids grids;
  evaluateUtilityInto(out.field, probability, requiredYaw, scene.task, energy, grids);
  out.costs = std::move(grids.costs);
  out.joules = std::move(grids.joules);
  out.utility = std::move(grids.utility);
  out.byUtility = grids.byUtility;
  out.byProbability = grids.byProbability;
  const auto t2 = Clock::now();
  out.travelMs = std::chrono::duration<double, std::milli>(t1 - t0).count();
  out.utilityMs = std::chrono::duration<double, std::milli>(t2 - t1).count();
  return out;
}

}  // namespace arplace
