// The travel-time search on demand (travel_search.hpp): every answer equals the complete field's,
// bit for bit, on random worlds with walls, islands that cannot be reached, plateaus of equal p and
// several weights; the limit a choice is decided at does not depend on earlier questions; and a
// bounded search settles a small part of a large open world.
#include "arplace/utility/travel_search.hpp"

#include "arplace/base/error.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace arplace {
namespace travel_search_test {  // named: the unity build puts several test files in one unit

TaskWeights weights(double wS, double wT, double wE = 0.0) { return test::taskWeights(wS, wT, wE); }

// A 16 m x 12 m world at 10 cm: random furniture, a wall with a door, and a walled island (free
// inside, never reachable) holding part of the probability.
struct World {
  Grid blocked;
  Grid probability, yaw;
  explicit World(unsigned seed) {
    const GridGeometry g = GridGeometry::covering(0.0, 0.0, 16.0, 12.0, 0.1);
    blocked = Grid(g, 0.0f);
    probability = Grid(g, 0.0f);
    yaw = Grid(g, std::numeric_limits<float>::quiet_NaN());
    std::mt19937 rng(seed);
    std::bernoulli_distribution furniture(0.03);
    for (float& v : blocked.data()) v = furniture(rng) ? 1.0f : 0.0f;
    for (int y = 0; y < g.height; ++y)
      if (y < 50 || y > 56) blocked.at(80, y) = 1.0f;  // a wall at x = 8 m with a door
    for (int y = 90; y <= 110; ++y)
      for (int x = 130; x <= 150; ++x)
        blocked.at(x, y) = (x == 130 || x == 150 || y == 90 || y == 110) ? 1.0f : 0.0f;  // the island
    // Probability: a blob beyond the wall, a plateau of p = 0.9 near the start, the island.
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x) {
        float p = 0.0f;
        const double bx = (x - 110) * 0.1, by = (y - 40) * 0.1;
        if (bx * bx + by * by < 1.0) p = 0.95f * u(rng);
        if (x >= 30 && x < 36 && y >= 30 && y < 34) p = 0.9f;
        if (x > 132 && x < 148 && y > 92 && y < 108) p = 1.0f;
        if (p > 0.0f && blocked.at(x, y) == 0.0f) {
          probability.at(x, y) = p;
          yaw.at(x, y) = static_cast<float>(u(rng) * 6.0 - 3.0);
        }
      }
  }
};

void expectSameChoice(const PlaceChoice& a, const PlaceChoice& b) {
  ASSERT_EQ(a.found, b.found);
  if (!a.found) return;
  EXPECT_EQ(a.ix, b.ix);
  EXPECT_EQ(a.iy, b.iy);
  EXPECT_EQ(a.utility, b.utility);
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.seconds, b.seconds);
  EXPECT_EQ(a.joules, b.joules);
}

TEST(TravelSearch, ChoicesEqualTheCompleteFieldsForManyWeightsAndStarts) {
  const World w(3);
  MotionModel m;
  m.backwardSpeed = 0.07;  // not its own reversal
  EnergyModel e;
  int bounded = 0;
  for (const Pose2& start : {Pose2{2.0, 2.0, 0.3}, Pose2{7.0, 9.0, -2.0}, Pose2{12.0, 2.5, 1.0}}) {
    const TravelTimeField full = computeTravelTime(w.blocked, start, m);
    UtilityGrids grids;
    for (const TaskWeights& t : {weights(30, 0.1), weights(30, 0.0), weights(300, 1.0), weights(30, 0.5, 0.2)}) {
      SCOPED_TRACE(t.wTime);
      evaluateUtilityInto(full, w.probability, w.yaw, t, e, grids);
      TravelTimeSearch search;
      search.start(w.blocked, start, m);
      double decidedAt = 0.0;
      expectSameChoice(search.bestByUtility(w.probability, w.yaw, t, e, {.decidedAt = &decidedAt}), grids.byUtility);
      if (t.wTime == 0.0) {
        EXPECT_EQ(decidedAt, kInf);  // no bound without time
      }
      if (!search.field().complete()) ++bounded;
      // (The cells of highest p are on the island: the search must complete to know they are not
      // reached.)
      expectSameChoice(search.bestByProbability(w.probability, w.yaw, t, e), grids.byProbability);
      // The grids within the decided limit are the complete field's there.
      UtilityGrids within;
      utilityGridsWithin(search.field(), w.probability, w.yaw, t, e, std::min(decidedAt, search.field().exactUpTo()),
                         supportWindow(w.probability), within);
      for (std::size_t i = 0; i < within.utility.data().size(); ++i)
        if (within.costs.seconds.data()[i] < kInf) {
          ASSERT_EQ(within.utility.data()[i], grids.utility.data()[i]);
          ASSERT_EQ(within.joules.data()[i], grids.joules.data()[i]);
        }
    }
  }
  EXPECT_GT(bounded, 0);  // some choices were decided before the search covered the world
}

TEST(TravelSearch, CostsOfCellsEqualTheCompleteFieldsIncludingUnreachableOnes) {
  const World w(5);
  const Pose2 start{3.0, 6.0, 2.5};
  const TravelTimeField full = computeTravelTime(w.blocked, start);
  TravelTimeSearch search;
  search.start(w.blocked, start, MotionModel{});
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> x(0, w.blocked.width() - 1), y(0, w.blocked.height() - 1);
  for (int n = 0; n < 300; ++n) {
    const int ix = x(rng), iy = y(rng);
    const double yaw = n % 3 == 0 ? std::numeric_limits<double>::quiet_NaN() : 0.01 * n - 1.5;
    const TravelCost a = search.costTo(ix, iy, yaw);
    const TravelCost b = std::isnan(yaw) ? full.costAnyYaw(ix, iy) : full.costTo(ix, iy, yaw);
    ASSERT_EQ(a.seconds, b.seconds) << ix << " " << iy;
    if (b.reachable()) {
      ASSERT_EQ(a.metres, b.metres);
      ASSERT_EQ(a.radians, b.radians);
    }
  }
  // A blocked cell is known unreachable at once; a free cell of the island only once every
  // reachable state is settled.
  TravelTimeSearch fresh;
  fresh.start(w.blocked, start, MotionModel{});
  EXPECT_FALSE(fresh.costTo(130, 100, 0.0).reachable());
  EXPECT_FALSE(fresh.field().complete());
  EXPECT_FALSE(fresh.costTo(140, 100, 0.0).reachable());
  EXPECT_TRUE(fresh.field().complete());
}

TEST(TravelSearch, GridsWrittenAgainOverOtherWindowsEqualFreshOnes) {
  const World w(11);
  const TaskWeights t = weights(30, 0.1);
  TravelTimeSearch search;
  search.start(w.blocked, Pose2{2.0, 2.0, 0.0}, MotionModel{});
  search.searchUpTo(60.0);
  UtilityGrids reused;
  utilityGridsWithin(search.field(), w.probability, w.yaw, t, EnergyModel{}, 60.0, CellWindow{0, 0, 100, 80}, reused);
  // Restarted elsewhere (on the same mask) and written over another window: as if fresh.
  search.restart(Pose2{12.0, 3.0, 1.0}, MotionModel{});
  search.searchUpTo(40.0);
  utilityGridsWithin(search.field(), w.probability, w.yaw, t, EnergyModel{}, 40.0, CellWindow{90, 20, 160, 70}, reused);
  UtilityGrids fresh;
  utilityGridsWithin(search.field(), w.probability, w.yaw, t, EnergyModel{}, 40.0, CellWindow{90, 20, 160, 70}, fresh);
  for (std::size_t i = 0; i < fresh.utility.data().size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint32_t>(reused.utility.data()[i]), std::bit_cast<std::uint32_t>(fresh.utility.data()[i]));
    ASSERT_EQ(reused.costs.seconds.data()[i], fresh.costs.seconds.data()[i]);
    ASSERT_EQ(reused.costs.radians.data()[i], fresh.costs.radians.data()[i]);
  }
  EXPECT_THROW(utilityGridsWithin(search.field(), w.probability, w.yaw, t, EnergyModel{}, 41.0,
                                  CellWindow::all(w.probability.geometry()), fresh),
               PreconditionError);  // beyond what the field is searched to
}

TEST(TravelSearch, TheDecidedLimitDoesNotDependOnEarlierQuestions) {
  const World w(7);
  const Pose2 start{2.5, 3.0, 0.0};
  const TaskWeights t = weights(30, 0.1);
  TravelTimeSearch a, b;
  a.start(w.blocked, start, MotionModel{});
  b.start(w.blocked, start, MotionModel{});
  b.searchUpTo(200.0);  // an earlier question drove b far
  double atA = 0.0, atB = 0.0;
  expectSameChoice(a.bestByUtility(w.probability, w.yaw, t, EnergyModel{}, {.decidedAt = &atA}),
                   b.bestByUtility(w.probability, w.yaw, t, EnergyModel{}, {.decidedAt = &atB}));
  EXPECT_EQ(atA, atB);
  EXPECT_LT(atA, 200.0);
  EXPECT_LT(a.settledStates(), b.settledStates());
}

TEST(TravelSearch, ABoundedChoiceInALargeOpenWorldSettlesASmallPartOfIt) {
  // 60 m x 60 m at 5 cm (1.44 million cells, 11.5 million states); a place 2 m from the robot.
  const GridGeometry g = GridGeometry::covering(0.0, 0.0, 60.0, 60.0, 0.05);
  const Grid blocked(g, 0.0f);
  Grid p(g, 0.0f), yaw(g, std::numeric_limits<float>::quiet_NaN());
  for (int y = 600; y < 620; ++y)
    for (int x = 640; x < 660; ++x) {
      p.at(x, y) = 0.5f + 0.02f * static_cast<float>(x - 640);
      yaw.at(x, y) = 0.0f;
    }
  TravelTimeSearch search;
  search.start(blocked, Pose2{30.0, 30.5, 0.0}, MotionModel{});
  const PlaceChoice c = search.bestByUtility(p, yaw, weights(30, 0.1), EnergyModel{});
  ASSERT_TRUE(c.found);
  EXPECT_LT(search.settledStates(), g.cellCount() * 8 / 20);
  EXPECT_FALSE(search.field().complete());
}

TEST(TravelSearch, GivingUpWhenNoCellCanReachTheTarget) {
  const World w(9);
  TravelTimeSearch search;
  search.start(w.blocked, Pose2{2.0, 2.0, 0.0}, MotionModel{});
  bool hopeless = false;
  const PlaceChoice c = search.bestByUtility(w.probability, w.yaw, weights(30, 0.1), EnergyModel{},
                                             {.giveUpBelow = 100.0, .offset = 0.0, .hopeless = &hopeless});
  EXPECT_TRUE(hopeless);  // u <= p w_S <= 30 < 100
  EXPECT_FALSE(c.found);
  EXPECT_FALSE(search.field().complete());
  const CellWindow support = supportWindow(w.probability);
  const PlaceChoice d = search.bestByUtility(w.probability, w.yaw, weights(30, 0.1), EnergyModel{},
                                             {.giveUpBelow = 10.0, .hopeless = &hopeless, .support = &support});
  EXPECT_FALSE(hopeless);
  EXPECT_TRUE(d.found);
}

TEST(TravelSearch, QuestionsBeforeStartAndOfOtherGridsAreRefused) {
  TravelTimeSearch search;
  const Grid free(GridGeometry::covering(0.0, 0.0, 1.0, 1.0, 0.1));
  EXPECT_THROW(search.costTo(0, 0, 0.0), PreconditionError);
  EXPECT_THROW(search.searchUpTo(1.0), PreconditionError);
  search.start(free, Pose2{0.5, 0.5, 0.0}, MotionModel{});
  const Grid other(GridGeometry::covering(0.0, 0.0, 2.0, 1.0, 0.1), 0.5f);
  EXPECT_THROW(search.bestByUtility(other, other, weights(30, 1), EnergyModel{}), PreconditionError);
  EXPECT_THROW(search.costTo(0, 0, kInf), PreconditionError);
  EXPECT_THROW(search.start(free, Pose2{5.0, 0.5, 0.0}, MotionModel{}), InvalidInput);
}

}  // namespace travel_search_test
}  // namespace arplace
