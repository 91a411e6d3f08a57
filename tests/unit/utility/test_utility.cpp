// Utility-based ARPlaces (dissertation 6.2, eq. 6.1): the arithmetic of Figs. 6.9 and 6.11 and of
// section 6.3.1, -inf cells, energy, and the properties of the choice under w_time.
#include "arplace/utility/utility.hpp"

#include "arplace/base/error.hpp"
#include "arplace/utility/passability.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

namespace arplace {
namespace {


TaskWeights weights(double wS, double wT, double wE = 0.0) { return test::taskWeights(wS, wT, wE); }

// Section 6.3.1: u* = 0.967 * 330.0 s + 1.0 * (-71.47 s) = 247.6 s.
TEST(CellUtility, Section631Example) {
  EXPECT_NEAR(cellUtility(0.967, 71.47, kInf, weights(330.0, 1.0), EnergyModel{}), 247.6, 0.05);
}

struct FigureRow {
  double p, wS, wT, uT, u;  // u_T = -t as printed, u* as printed
};

// One table side (L or R) of Fig. 6.9 and Fig. 6.11. p is printed with two decimals and u* as an
// integer, so the recomputed utility agrees within 0.005 w_S + 0.5 s.
void expectRow(const FigureRow& row) {
  const double u = cellUtility(row.p, -row.uT, kInf, weights(row.wS, row.wT), EnergyModel{});
  EXPECT_NEAR(u, row.u, 0.005 * row.wS + 0.5 + 1e-6) << "p " << row.p << " wS " << row.wS << " wT " << row.wT;
}

TEST(CellUtility, Figure69RowsAndTheChosenSide) {
  // Experiments 1-3: tasks A-C (w_S = 30, 330, 2520 s), w_T = 1.
  const FigureRow l1{0.97, 30, 1.0, -71.0, -42}, r1{0.67, 30, 1.0, -36.9, -17};
  const FigureRow l2{0.94, 330, 1.0, -71.3, 238}, r2{0.65, 330, 1.0, -36.9, 177};
  const FigureRow l3{0.93, 2520, 1.0, -71.3, 2267};
  for (const FigureRow& row : {l1, r1, l2, r2, l3}) expectRow(row);
  // Row 3 R is printed as p 0.69, u* 1715 s, which needs p = 0.6952 (0.69 is a rounded 0.695).
  const FigureRow r3{0.6952, 2520, 1.0, -36.9, 1715};
  expectRow(r3);
  const auto u = [](const FigureRow& r) { return cellUtility(r.p, -r.uT, kInf, weights(r.wS, r.wT), EnergyModel{}); };
  EXPECT_GT(u(r1), u(l1));  // task A: the near right side wins
  EXPECT_GT(u(l2), u(r2));  // task B: the better left side
  EXPECT_GT(u(l3), u(r3));  // task C: the left side
}

TEST(CellUtility, Figure611ImportanceOfTimeFlipsTheSide) {
  // Task A, w_T = 0, 0.3, 1, 3, 10 (experiments 1-5) and task B, w_T = 1, 3, 10 (6-8).
  const FigureRow rows[][2] = {
      {{0.93, 30, 0.0, -71.3, 28}, {0.66, 30, 0.0, -37.4, 20}},
      {{0.95, 30, 0.3, -71.3, 7}, {0.68, 30, 0.3, -36.9, 9}},
      {{0.95, 30, 1.0, -70.8, -42}, {0.66, 30, 1.0, -36.9, -16}},
      {{0.94, 30, 3.0, -71.3, -186}, {0.66, 30, 3.0, -36.4, -88}},
      {{0.00002, 30, 10.0, -67.3, -672}, {0.00002, 30, 10.0, -32.7, -326}},
      {{0.96, 330, 1.0, -71.3, 244}, {0.69, 330, 1.0, -37.4, 193}},
      {{0.95, 330, 3.0, -70.8, 100}, {0.65, 330, 3.0, -36.9, 104}},
      {{0.94, 330, 10.0, -70.8, -398}, {0.67, 330, 10.0, -36.9, -147}},
  };
  const bool leftWins[] = {true, false, false, false, false, true, false, false};
  for (int i = 0; i < 8; ++i) {
    // Rows 2 and 5 are printed inconsistently by up to 1 s beyond rounding (the printed p and t
    // are themselves rounded); the tolerance covers it.
    for (const FigureRow& row : rows[i]) {
      const double u = cellUtility(row.p, -row.uT, kInf, weights(row.wS, row.wT), EnergyModel{});
      EXPECT_NEAR(u, row.u, 0.005 * row.wS + 1.5) << "experiment " << i + 1;
    }
    const double ul = cellUtility(rows[i][0].p, -rows[i][0].uT, kInf, weights(rows[i][0].wS, rows[i][0].wT), {});
    const double ur = cellUtility(rows[i][1].p, -rows[i][1].uT, kInf, weights(rows[i][1].wS, rows[i][1].wT), {});
    EXPECT_EQ(ul > ur, leftWins[i]) << "experiment " << i + 1;
  }
}

TEST(CellUtility, MinusInfinityWherePIsZeroOrTheCellUnreachable) {
  EXPECT_EQ(cellUtility(0.0, 10.0, 0.0, weights(30, 1), {}), -kInf);
  EXPECT_EQ(cellUtility(std::nan(""), 10.0, 0.0, weights(30, 1), {}), -kInf);
  EXPECT_EQ(cellUtility(0.9, kInf, kInf, weights(30, 1), {}), -kInf);
  EXPECT_EQ(cellUtility(0.9, kInf, kInf, weights(30, 0), {}), -kInf);  // unreachable whatever w_T
  EXPECT_NEAR(cellUtility(0.5, 40.0, std::nan(""), weights(30, 0), {}), 15.0, 1e-12);  // w_E = 0: no energy
  EXPECT_THROW(cellUtility(1.5, 1.0, 0.0, weights(30, 1), {}), PreconditionError);
  EXPECT_THROW(cellUtility(0.5, 1.0, 0.0, weights(30, -1), {}), PreconditionError);
}

TEST(Energy, DriveTurnAndGraspOverChargePower) {
  EnergyModel e;
  e.joulesPerMetre = 50.0;
  e.joulesPerRadian = 20.0;
  e.graspJoules = 400.0;
  e.chargeWatts = 100.0;
  const TravelCost c{30.0, 2.0, kPi};
  EXPECT_NEAR(placeEnergy(c, e), 100.0 + 20.0 * kPi + 400.0, 1e-9);
  EXPECT_EQ(placeEnergy(TravelCost{}, e), kInf);
  // u = p w_S - w_T t - w_E e / P
  EXPECT_NEAR(cellUtility(0.8, 30.0, 600.0, weights(30, 1, 2), e), 24.0 - 30.0 - 2.0 * 6.0, 1e-9);
  EXPECT_NO_THROW(validateEnergyModel(e, "robot.yaml"));
  e.chargeWatts = 0.0;
  try {
    validateEnergyModel(e, "robot.yaml");
    FAIL();
  } catch (const InvalidInput& err) {
    EXPECT_NE(std::string(err.what()).find("robot.yaml: energy.charge_watts"), std::string::npos) << err.what();
  }
  e = EnergyModel{};
  e.joulesPerMetre = -1.0;
  EXPECT_THROW(validateEnergyModel(e), InvalidInput);
}

struct RandomGrids {
  Grid p, t;
};

RandomGrids randomGrids(unsigned seed, int n = 30) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const GridGeometry g = GridGeometry::covering(0, 0, n * 0.05, n * 0.05, 0.05);
  RandomGrids r{Grid(g), Grid(g)};
  for (std::size_t i = 0; i < g.cellCount(); ++i) {
    r.p.data()[i] = u01(rng) < 0.3 ? 0.0f : static_cast<float>(u01(rng));
    r.t.data()[i] = static_cast<float>(5.0 + 100.0 * u01(rng));
  }
  return r;
}

TEST(UtilityGrid, WithoutTimeTheUtilityOptimumIsTheProbabilityOptimum) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const RandomGrids r = randomGrids(seed);
    const Grid u = utilityGrid(r.p, r.t, nullptr, weights(30, 0), {});
    const PlaceChoice byU = bestByUtility(r.p, r.t, nullptr, nullptr, weights(30, 0), {});
    const PlaceChoice byP = bestByProbability(u, r.p, r.t, nullptr, nullptr);
    ASSERT_TRUE(byU.found);
    EXPECT_EQ(byU.ix, byP.ix);
    EXPECT_EQ(byU.iy, byP.iy);
    const CellValue am = argmax(r.p);
    EXPECT_EQ(byP.ix, am.ix);
    EXPECT_EQ(byP.iy, am.iy);
    EXPECT_NEAR(byU.utility, 30.0 * byP.p, 1e-4);
  }
}

TEST(UtilityGrid, RaisingTheImportanceOfTimeNeverLengthensTheChosenDrive) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const RandomGrids r = randomGrids(seed);
    double previousT = kInf, previousP = 2.0;
    for (double wT : {0.0, 0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 100.0}) {
      const Grid u = utilityGrid(r.p, r.t, nullptr, weights(30, wT), {});
      const PlaceChoice c = bestByUtility(r.p, r.t, nullptr, nullptr, weights(30, wT), {});
      ASSERT_TRUE(c.found);
      EXPECT_LE(c.seconds, previousT) << "seed " << seed << " w_T " << wT;
      EXPECT_LE(c.p, previousP) << "seed " << seed << " w_T " << wT;  // and never gains success
      previousT = c.seconds;
      previousP = c.p;
    }
  }
}

TEST(UtilityGrid, CellsWithoutProbabilityOrUnreachableAreMinusInfinity) {
  const GridGeometry g = GridGeometry::covering(0, 0, 0.2, 0.05, 0.05);  // 4 x 1
  Grid p(g), t(g);
  const float inf = std::numeric_limits<float>::infinity();
  p.at(0, 0) = 0.0f;  t.at(0, 0) = 1.0f;
  p.at(1, 0) = 0.9f;  t.at(1, 0) = inf;
  p.at(2, 0) = 0.5f;  t.at(2, 0) = 10.0f;
  p.at(3, 0) = 0.4f;  t.at(3, 0) = 2.0f;
  const Grid u = utilityGrid(p, t, nullptr, weights(30, 1), {});
  EXPECT_EQ(u.at(0, 0), -inf);
  EXPECT_EQ(u.at(1, 0), -inf);
  EXPECT_FLOAT_EQ(u.at(2, 0), 5.0f);
  EXPECT_FLOAT_EQ(u.at(3, 0), 10.0f);
  const PlaceChoice c = bestByUtility(p, t, nullptr, nullptr, weights(30, 1), {});
  EXPECT_EQ(c.ix, 3);
  EXPECT_NEAR(c.utility, 10.0, 1e-6);
  EXPECT_NEAR(c.seconds, 2.0, 1e-6);
  // By probability: the unreachable 0.9 cell is still the highest p (reported with u = -inf).
  const PlaceChoice q = bestByProbability(u, p, t, nullptr, nullptr);
  EXPECT_EQ(q.ix, 1);
  EXPECT_EQ(q.utility, -kInf);
  // Nothing finite: not found.
  Grid zero(g, 0.0f);
  EXPECT_FALSE(bestByUtility(zero, t, nullptr, nullptr, weights(30, 1), {}).found);
  EXPECT_FALSE(bestByProbability(zero, zero, t, nullptr, nullptr).found);
  // An energy weight needs an energy grid.
  EXPECT_THROW(utilityGrid(p, t, nullptr, weights(30, 1, 1), {}), PreconditionError);
}

TEST(UtilityGrid, TiesGoToTheHigherProbabilityThenTheShorterDrive) {
  const GridGeometry g = GridGeometry::covering(0, 0, 0.15, 0.05, 0.05);  // 3 x 1
  Grid p(g), t(g);
  // u = 30 p - t: 30*0.5 - 5 = 10 and 30*0.6 - 8 = 10 (up to the float 0.6) and the same again.
  p.at(0, 0) = 0.5f;  t.at(0, 0) = 5.0f;
  p.at(1, 0) = 0.6f;  t.at(1, 0) = 8.0f;
  p.at(2, 0) = 0.6f;  t.at(2, 0) = 8.0f;
  EXPECT_EQ(bestByUtility(p, t, nullptr, nullptr, weights(30, 1), {}).ix, 1);
  t.at(2, 0) = 7.0f;
  EXPECT_EQ(bestByUtility(p, t, nullptr, nullptr, weights(30, 1), {}).ix, 2);
}

TEST(UtilityGrid, OnAPlateauWithoutTimeTheChoiceIsTheCellDeepestInsideIt) {
  // A 5 x 5 plateau of p = 1 in a 9 x 7 grid of p = 0.5; the robot comes from the left, so the
  // nearest plateau cell is on its rim. With w_T = 0 the place must not be decided by the drive.
  const GridGeometry g = GridGeometry::covering(0, 0, 0.45, 0.35, 0.05);  // 9 x 7
  Grid p(g, 0.5f), t(g);
  for (int iy = 0; iy < 7; ++iy)
    for (int ix = 0; ix < 9; ++ix) t.at(ix, iy) = 10.0f + static_cast<float>(ix);
  for (int iy = 1; iy <= 5; ++iy)
    for (int ix = 2; ix <= 6; ++ix) p.at(ix, iy) = 1.0f;
  const Grid u = utilityGrid(p, t, nullptr, weights(30.0, 0.0), EnergyModel{});
  const PlaceChoice byU = bestByUtility(p, t, nullptr, nullptr, weights(30.0, 0.0), EnergyModel{});
  EXPECT_EQ(byU.ix, 4);
  EXPECT_EQ(byU.iy, 3);
  const PlaceChoice byP = bestByProbability(u, p, t, nullptr, nullptr);
  EXPECT_EQ(byP.ix, 4);
  EXPECT_EQ(byP.iy, 3);
  // With time, the shorter drive wins: it lowers u.
  const Grid ut = utilityGrid(p, t, nullptr, weights(30.0, 0.1), EnergyModel{});
  EXPECT_EQ(bestByUtility(p, t, nullptr, nullptr, weights(30.0, 0.1), EnergyModel{}).ix, 2);
}

TEST(RequiredYaw, FromTheArplaceSources) {
  ObjectArplace a;
  a.probability = Grid(GridGeometry::covering(0, 0, 0.15, 0.05, 0.05), 0.0f);
  a.label = {-1, 0, 1};
  a.sources.resize(2);
  a.sources[0].yaw = 0.5;
  a.sources[1].yaw = -kPi / 2;
  const Grid y = requiredYawGrid(a);
  EXPECT_TRUE(std::isnan(y.at(0, 0)));
  EXPECT_FLOAT_EQ(y.at(1, 0), 0.5f);
  EXPECT_FLOAT_EQ(y.at(2, 0), static_cast<float>(-kPi / 2));
  a.label = {0, 2, 1};
  EXPECT_THROW(requiredYawGrid(a), PreconditionError);
}

// A table with a good place on its far (west) side and a poorer one on its near (east) side, as
// in the dissertation's default scenario (6.3.1): the utility choice moves to the near side when
// time becomes important, and the travel time includes the final turn to face the table.
TEST(EvaluatePlaceUtility, TradesSuccessForTimeAroundATable) {
  Scene scene;
  scene.robot.pose = Pose2{4.5, 3.9, -kPi / 2};
  scene.tables.push_back(Table::rectangle("kitchen_table", Pose2{3.1, 1.7, kPi / 2}, 1.2, 0.8));
  const GridGeometry g = GridGeometry::covering(1.0, 0.0, 5.5, 4.5, 0.05);
  Grid p(g, 0.0f);
  Grid yaw(g, std::numeric_limits<float>::quiet_NaN());
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const Vector2 c = g.cellCentre(ix, iy);
      if (std::abs(c.x() - 2.3) < 0.051 && std::abs(c.y() - 1.85) < 0.051) {
        p.at(ix, iy) = 0.95f;  // west side, facing east
        yaw.at(ix, iy) = 0.0f;
      } else if (std::abs(c.x() - 3.85) < 0.051 && std::abs(c.y() - 1.65) < 0.051) {
        p.at(ix, iy) = 0.65f;  // east side, facing west
        yaw.at(ix, iy) = static_cast<float>(kPi);
      }
    }
  scene.task = weights(30, 0);
  const PlaceUtility slow = evaluatePlaceUtility(scene, 0.25, p, yaw);
  ASSERT_TRUE(slow.byUtility.found);
  EXPECT_LT(slow.byUtility.x, 3.0);  // the better, farther side
  EXPECT_EQ(slow.byUtility.ix, slow.byProbability.ix);
  EXPECT_EQ(slow.byUtility.iy, slow.byProbability.iy);
  scene.task = weights(30, 1);
  const PlaceUtility fast = evaluatePlaceUtility(scene, 0.25, p, yaw);
  ASSERT_TRUE(fast.byUtility.found);
  EXPECT_GT(fast.byUtility.x, 3.0);  // the nearer side
  EXPECT_LT(fast.byUtility.seconds, fast.byProbability.seconds);
  EXPECT_LT(fast.byUtility.p, fast.byProbability.p);
  EXPECT_NEAR(fast.byUtility.utility, 30.0 * fast.byUtility.p - fast.byUtility.seconds, 1e-3);
  // The far side is farther: the robot drives around the grown table.
  EXPECT_GT(fast.byProbability.seconds, fast.byUtility.seconds + 10.0);
  // The final turn is included: facing west at the east place needs a turn from facing south.
  const int ix = fast.byUtility.ix, iy = fast.byUtility.iy;
  EXPECT_NEAR(fast.byUtility.seconds, fast.field.timeTo(ix, iy, kPi), 1e-4);
  EXPECT_GT(fast.byUtility.seconds, fast.field.costAnyYaw(ix, iy).seconds - 1e-6);
  EXPECT_EQ(fast.blocked.at(g.cellOf({3.1, 1.7})->x(), g.cellOf({3.1, 1.7})->y()), 1.0f);
  // Energy enters with w_E.
  scene.task = weights(30, 1, 1);
  const PlaceUtility withEnergy = evaluatePlaceUtility(scene, 0.25, p, yaw);
  EXPECT_NEAR(withEnergy.byUtility.utility,
              30.0 * withEnergy.byUtility.p - withEnergy.byUtility.seconds - withEnergy.byUtility.joules / 100.0, 1e-3);
  EXPECT_GT(withEnergy.byUtility.joules, EnergyModel{}.graspJoules);
}


// A table and a chair in a 4.5 m x 4.5 m room at 5 cm, and the travel time from a robot at its
// north side (for the sparse-versus-dense comparisons below).
GridGeometry tableWorldGeometry() { return GridGeometry::covering(1.0, 0.0, 5.5, 4.5, 0.05); }

TravelTimeField tableWorldField() {
  Scene scene;
  scene.robot.pose = Pose2{4.5, 3.9, -kPi / 2};
  scene.tables.push_back(Table::rectangle("t", Pose2{3.1, 1.7, kPi / 2}, 1.2, 0.8));
  scene.obstacles.push_back({"chair", Pose2{2.3, 1.1, 0.3}, 0.45, 0.45, std::nullopt});
  return computeTravelTime(blockedCells(scene, tableWorldGeometry(), 0.25), scene.robot.pose);
}

TEST(BestByUtilityFrom, EqualsTheDenseChoiceBitForBit) {
  // A table and an obstacle, random sparse probabilities with random yaws (some NaN: any yaw), a
  // few exact ties; every weight combination.
  const GridGeometry g = tableWorldGeometry();
  const TravelTimeField field = tableWorldField();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    Grid p(g, 0.0f);
    Grid yaw(g, std::numeric_limits<float>::quiet_NaN());
    for (int iy = 0; iy < g.height; ++iy)
      for (int ix = 0; ix < g.width; ++ix) {
        if (unit(rng) > 0.05) continue;
        p.at(ix, iy) = trial % 4 == 0 ? 0.5f : static_cast<float>(unit(rng));  // ties in p
        if (unit(rng) < 0.8) yaw.at(ix, iy) = static_cast<float>(-kPi + 2.0 * kPi * unit(rng));
      }
    TaskWeights w = weights(30.0 * (1 + trial % 3), trial % 2 == 0 ? 0.0 : 0.3 * trial, trial % 5 == 0 ? 0.5 : 0.0);
    const EnergyModel energy;
    const TravelCostGrids costs = field.costGrids(yaw);
    const Grid joules = energyGrid(costs, energy);
    const PlaceChoice dense = bestByUtility(p, costs.seconds, &joules, &yaw, w, energy);
    const PlaceChoice sparse = bestByUtilityFrom(field, p, yaw, w, energy);
    ASSERT_EQ(dense.found, sparse.found) << trial;
    EXPECT_EQ(dense.ix, sparse.ix) << trial;
    EXPECT_EQ(dense.iy, sparse.iy) << trial;
    EXPECT_EQ(dense.utility, sparse.utility) << trial;
    EXPECT_EQ(dense.p, sparse.p) << trial;
    EXPECT_EQ(dense.seconds, sparse.seconds) << trial;
    EXPECT_EQ(dense.joules, sparse.joules) << trial;
    EXPECT_TRUE(dense.yaw == sparse.yaw || (std::isnan(dense.yaw) && std::isnan(sparse.yaw))) << trial;
  }
  // Nothing with p > 0: not found.
  EXPECT_FALSE(bestByUtilityFrom(field, Grid(g, 0.0f), Grid(g, 0.0f), weights(30, 1), EnergyModel{}).found);
  EXPECT_THROW(bestByUtilityFrom(field, Grid(GridGeometry::covering(0, 0, 1, 1, 0.05)),
                                 Grid(GridGeometry::covering(0, 0, 1, 1, 0.05)), weights(30, 1), EnergyModel{}),
               PreconditionError);
}

TEST(EvaluateUtilityInto, EqualsTheFiveStepsBitForBit) {
  // As above, with many distinct yaws (more than the turn cache holds) and one output re-used
  // over every trial.
  const GridGeometry g = tableWorldGeometry();
  const TravelTimeField field = tableWorldField();
  const auto sameBits = [](const Grid& a, const Grid& b) {
    return a.geometry() == b.geometry() &&
           std::memcmp(a.data().data(), b.data().data(), a.data().size() * sizeof(float)) == 0;
  };
  const auto sameChoice = [](const PlaceChoice& a, const PlaceChoice& b) {
    const bool sameYaw = a.yaw == b.yaw || (std::isnan(a.yaw) && std::isnan(b.yaw));
    const bool sameJoules = a.joules == b.joules || (std::isnan(a.joules) && std::isnan(b.joules));
    return a.found == b.found && a.ix == b.ix && a.iy == b.iy && a.utility == b.utility && a.p == b.p &&
           a.seconds == b.seconds && sameJoules && sameYaw && a.x == b.x && a.y == b.y;
  };
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  UtilityGrids fused;
  for (int trial = 0; trial < 12; ++trial) {
    Grid p(g, 0.0f);
    Grid yaw(g, std::numeric_limits<float>::quiet_NaN());
    const int yawCount = trial % 2 == 0 ? 4 : 40;
    for (int iy = 0; iy < g.height; ++iy)
      for (int ix = 0; ix < g.width; ++ix) {
        if (unit(rng) > 0.1) continue;
        p.at(ix, iy) = trial % 3 == 0 ? 0.5f : static_cast<float>(unit(rng));  // ties in p
        const int k = static_cast<int>(unit(rng) * yawCount);
        if (unit(rng) < 0.8) yaw.at(ix, iy) = static_cast<float>(-kPi + 2.0 * kPi * k / yawCount);
      }
    const TaskWeights w = weights(30.0, trial % 4 == 0 ? 0.0 : 0.2 * trial, trial % 5 == 0 ? 0.5 : 0.0);
    const EnergyModel energy;
    const TravelCostGrids costs = field.costGrids(yaw);
    const Grid joules = energyGrid(costs, energy);
    const Grid u = utilityGrid(p, costs.seconds, &joules, w, energy);
    evaluateUtilityInto(field, p, yaw, w, energy, fused);
    EXPECT_TRUE(sameBits(fused.costs.seconds, costs.seconds)) << trial;
    EXPECT_TRUE(sameBits(fused.costs.metres, costs.metres)) << trial;
    EXPECT_TRUE(sameBits(fused.costs.radians, costs.radians)) << trial;
    EXPECT_TRUE(sameBits(fused.joules, joules)) << trial;
    EXPECT_TRUE(sameBits(fused.utility, u)) << trial;
    EXPECT_TRUE(sameChoice(fused.byUtility, bestByUtility(p, costs.seconds, &joules, &yaw, w, energy))) << trial;
    EXPECT_TRUE(sameChoice(fused.byProbability, bestByProbability(u, p, costs.seconds, &joules, &yaw))) << trial;
  }
  // Nothing with p > 0: neither choice is found, the grids are still filled.
  evaluateUtilityInto(field, Grid(g, 0.0f), Grid(g, 0.0f), weights(30, 1), EnergyModel{}, fused);
  EXPECT_FALSE(fused.byUtility.found);
  EXPECT_FALSE(fused.byProbability.found);
  EXPECT_TRUE(std::isfinite(fused.costs.seconds.at(60, 70)));
  Grid infiniteYaw(g, 0.0f);
  infiniteYaw.at(3, 3) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(evaluateUtilityInto(field, Grid(g, 0.0f), infiniteYaw, weights(30, 1), EnergyModel{}, fused),
               PreconditionError);
}

}  // namespace
}  // namespace arplace
