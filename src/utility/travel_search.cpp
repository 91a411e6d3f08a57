#include "arplace/utility/travel_search.hpp"

#include "arplace/base/error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace arplace {

void TravelTimeSearch::start(const Grid& blocked, const Pose2& start, const MotionModel& model) {
  started_ = false;
  completed_ = false;
  planner_.computeUpTo(blocked, start, model, 0.0, field_);
  start_ = start;
  started_ = true;
}

void TravelTimeSearch::restart(const Pose2& start, const MotionModel& model) {
  ARPLACE_REQUIRE(started_, "restart() needs an earlier start()");
  started_ = false;
  completed_ = false;
  planner_.restartUpTo(start, model, 0.0, field_);
  start_ = start;
  started_ = true;
}

void TravelTimeSearch::complete() {
  searchUpTo(kInf);
  completed_ = true;
}

void TravelTimeSearch::searchUpTo(double seconds) {
  ARPLACE_REQUIRE(started_, "start() the search first");
  planner_.resume(seconds, field_);
}

TravelCost TravelTimeSearch::costTo(int ix, int iy, double yaw) {
  ARPLACE_REQUIRE(started_, "start() the search first");
  ARPLACE_REQUIRE(!std::isinf(yaw), "final yaw must be finite or NaN");
  const auto current = [&] { return std::isnan(yaw) ? field_.costAnyYaw(ix, iy) : field_.costTo(ix, iy, yaw); };
  TravelCost c = current();
  // No move enters a blocked cell: unreachable unless the robot stands in it.
  const bool startCell = field_.startCell().x() == ix && field_.startCell().y() == iy;
  if (!(c.seconds < kInf) && planner_.blocked(ix, iy) && !startCell) return c;
  // A cost up to the searched time is exact. A later finite one is an upper bound: once every state
  // up to it is settled, the cheapest way to the cell is among them. An unreached cell is searched
  // for with doubling limits.
  double limit = std::max(kFirstSearchLimit, 2.0 * field_.exactUpTo());
  while (!(c.seconds <= field_.exactUpTo())) {
    searchUpTo(c.seconds < kInf ? c.seconds : limit);
    limit = 2.0 * std::max(limit, field_.exactUpTo());
    c = current();
  }
  return c;
}

PlaceChoice TravelTimeSearch::bestByUtility(const Grid& probability, const Grid& requiredYaw,
                                            const TaskWeights& weights, const EnergyModel& energy,
                                            const ChoiceOptions& options) {
  ARPLACE_REQUIRE(started_, "start() the search first");
  ARPLACE_REQUIRE(field_.geometry() == probability.geometry(), "travel-time field and probability grid must match");
  double* const decidedAt = options.decidedAt;
  const double giveUpBelow = options.giveUpBelow, offset = options.offset;
  bool* const hopeless = options.hopeless;
  if (hopeless != nullptr) *hopeless = false;
  const CellWindow window = options.support != nullptr ? *options.support : supportWindow(probability);
  const double wT = weights.wTime;
  double limit = wT > 0.0 && !completed_ ? kFirstSearchLimit : kInf;
  // A caller that does not ask for the limit gets the same choice from wherever the search stands.
  if (decidedAt == nullptr) limit = std::max(limit, field_.exactUpTo());
  // The double utility a choice was made by (its `utility` is the float the grid holds).
  const auto exactUtility = [&](const PlaceChoice& c) { return cellUtility(c.p, c.seconds, c.joules, weights, energy); };
  while (true) {
    searchUpTo(limit);
    // The field may be searched beyond `limit` by earlier questions; the choice looks at `limit`
    // only, so that it is decided at the same limit however far the field went. When no
    // reachable state takes longer than `limit`, what is not reached is unreachable.
    const bool exhausted = field_.complete() && field_.latestSettled() <= limit;
    const double at = exhausted ? kInf : limit;
    double pLater = 0.0;
    PlaceChoice c = bestByUtilityWithin(field_, probability, requiredYaw, weights, energy, at, window, pLater, &planner_);
    // Certain: every cell is reached, or none is left whose utility could beat or tie the best
    // (cells later than `at` have u < pLater w_S - w_T at, in the roundings of bestByUtilityFrom:
    // t >= float(at), and the double products and difference are monotonic in p and t; the energy
    // term only lowers u).
    bool certain = pLater == 0.0 || at == kInf;
    if (!certain && c.found) {
      double bound = pLater * weights.wSuccess;  // the operations of utility.cpp's utilityUnchecked
      bound -= wT * static_cast<double>(static_cast<float>(at));
      certain = exactUtility(c) > bound;
    }
    if (certain) {
      if (decidedAt != nullptr) *decidedAt = at;
      return c;
    }
    if (giveUpBelow > -kInf) {
      // Neither the best reached cell nor any later one can lift offset + u to giveUpBelow.
      const double later = pLater * weights.wSuccess - wT * at;
      const double best = std::max(c.found ? exactUtility(c) : -kInf, later);
      if (offset + best < giveUpBelow - 1e-3) {  // a margin far above the roundings of u
        if (hopeless != nullptr) *hopeless = true;
        if (decidedAt != nullptr) *decidedAt = at;
        return PlaceChoice{};
      }
    }
    // The limit at which the best cell so far would beat the bound (with a second of margin), kept
    // within 1.25 to 1.5 times the last one: the best cell so far is often a poor one on the rim of
    // the search whose bound would reach across the whole grid, while a better cell lies a little
    // farther (each step is one pass over the grid's support; the search costs the area it covers).
    const double needed = (pLater * weights.wSuccess - (c.found ? exactUtility(c) : 0.0)) / wT + 1.0;
    limit = std::clamp(c.found ? needed : kInf, 1.25 * limit, 1.5 * limit);
  }
}

PlaceChoice TravelTimeSearch::bestByProbability(const Grid& probability, const Grid& requiredYaw,
                                                const TaskWeights& weights, const EnergyModel& energy,
                                                const CellWindow* support) {
  ARPLACE_REQUIRE(started_, "start() the search first");
  ARPLACE_REQUIRE(field_.geometry() == probability.geometry(), "travel-time field and probability grid must match");
  ARPLACE_REQUIRE(requiredYaw.geometry() == probability.geometry(),
                  "probability and required-yaw grids must have the same geometry");
  const GridGeometry& g = probability.geometry();
  const std::size_t w = static_cast<std::size_t>(g.width);
  std::vector<std::size_t> tied;  // the cells of the largest p, row-major
  float bp = 0.0f;
  forEachCellIn(g, support != nullptr ? *support : supportWindow(probability), [&](std::size_t i) {
    const float p = probability.data()[i];
    if (!(p > 0.0f)) return;
    if (tied.empty() || p > bp) {
      tied.clear();
      bp = p;
    }
    if (p == bp) tied.push_back(i);
  });
  if (tied.empty()) return {};
  const auto costOf = [&](std::size_t i) {
    return costTo(static_cast<int>(i % w), static_cast<int>(i / w), requiredYaw.data()[i]);
  };
  // breakTies of utility.cpp: deepest, then the shorter drive (float, as the grids hold it), then
  // row-major.
  std::size_t chosen = tied.front();
  TravelCost cost;
  if (tied.size() == 1) {
    cost = costOf(chosen);
  } else {
    const std::vector<float> depth = depthInside(probability, bp);
    float deepest = depth[tied.front()];
    for (const std::size_t i : tied) deepest = std::max(deepest, depth[i]);
    bool first = true;
    for (const std::size_t i : tied) {
      if (depth[i] != deepest) continue;
      const TravelCost c = costOf(i);
      if (first || static_cast<float>(c.seconds) < static_cast<float>(cost.seconds)) {
        chosen = i;
        cost = c;
        first = false;
      }
    }
  }
  const int ix = static_cast<int>(chosen % w), iy = static_cast<int>(chosen / w);
  PlaceChoice out;
  out.found = true;
  out.ix = ix;
  out.iy = iy;
  const Vector2 centre = g.cellCentre(ix, iy);
  out.x = centre.x();
  out.y = centre.y();
  out.yaw = requiredYaw.at(ix, iy);
  out.p = bp;
  // The float roundings of evaluateUtilityInto's grids.
  const float t = static_cast<float>(cost.seconds);
  const TravelCost rounded{t, static_cast<float>(cost.metres), static_cast<float>(cost.radians)};
  const float e = static_cast<float>(placeEnergy(rounded, energy));
  out.seconds = t;
  out.joules = e;
  out.utility = static_cast<float>(cellUtility(bp, t, e, weights, energy));
  return out;
}

}  // namespace arplace
