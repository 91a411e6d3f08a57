// Travel time by Dijkstra over cells x 8 headings (dissertation 6.2.3.1): the figures of the
// motion model, analytic detours, unreachable cells, and a brute-force cross-check of the search.
#include "arplace/utility/travel_time.hpp"

#include "arplace/base/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace arplace {
namespace {

constexpr double kSqrt2 = 1.4142135623730951;

// A grid whose cell centres lie at multiples of the resolution: cell (i, j) has centre (i r, j r).
GridGeometry centredLattice(int width, int height, double r = 0.05) {
  GridGeometry g;
  g.origin = Vector2(-0.5 * r, -0.5 * r);
  g.resolution = r;
  g.width = width;
  g.height = height;
  return g;
}

MotionModel fastTurns() {
  MotionModel m;
  m.turnLeftSpeed = 1e9;
  m.turnRightSpeed = 1e9;
  return m;
}

TEST(Headings, YawsStepsAndNearest) {
  EXPECT_DOUBLE_EQ(headingYaw(0), 0.0);
  EXPECT_DOUBLE_EQ(headingYaw(2), kPi / 2);
  EXPECT_DOUBLE_EQ(headingYaw(4), kPi);
  EXPECT_DOUBLE_EQ(headingYaw(6), -kPi / 2);
  EXPECT_DOUBLE_EQ(headingYaw(7), -kPi / 4);
  EXPECT_TRUE((headingStep(1) == Index2(1, 1)).all());
  EXPECT_TRUE((headingStep(4) == Index2(-1, 0)).all());
  EXPECT_TRUE((headingStep(6) == Index2(0, -1)).all());
  for (int k = 0; k < kHeadingCount; ++k) {
    EXPECT_EQ(nearestHeading(headingYaw(k)), k);
    EXPECT_EQ(nearestHeading(headingYaw(k) + 0.3), k);
    EXPECT_EQ(nearestHeading(headingYaw(k) - 0.3), k);
    EXPECT_EQ(nearestHeading(headingYaw(k) + 2 * kPi), k);
  }
  EXPECT_EQ(nearestHeading(-kPi), 4);
  EXPECT_EQ(nearestHeading(0.9 * kPi / 8), 0);
  EXPECT_EQ(nearestHeading(1.1 * kPi / 8), 1);
  EXPECT_THROW(headingYaw(8), PreconditionError);
  EXPECT_THROW(nearestHeading(std::nan("")), PreconditionError);
}

TEST(FastestTurn, TakesTheShorterDirectionAtTheModelsSpeeds) {
  const MotionModel m;  // 6 deg/s both ways
  EXPECT_NEAR(fastestTurn(0.0, kPi / 2, m).seconds, 15.0, 1e-9);
  EXPECT_NEAR(fastestTurn(0.0, kPi / 2, m).radians, kPi / 2, 1e-12);
  EXPECT_NEAR(fastestTurn(0.0, -kPi / 4, m).seconds, 7.5, 1e-9);
  EXPECT_NEAR(fastestTurn(3.0, -3.0, m).radians, 2 * kPi - 6.0, 1e-12);  // across +-pi
  EXPECT_NEAR(fastestTurn(0.0, kPi, m).seconds, 30.0, 1e-9);
  EXPECT_EQ(fastestTurn(1.0, 1.0, m).seconds, 0.0);
  MotionModel slowLeft = m;
  slowLeft.turnLeftSpeed = m.turnRightSpeed / 4;
  // 90 deg left takes 60 s; 270 deg right takes 45 s.
  EXPECT_NEAR(fastestTurn(0.0, kPi / 2, slowLeft).seconds, 45.0, 1e-9);
  EXPECT_NEAR(fastestTurn(0.0, kPi / 2, slowLeft).radians, 1.5 * kPi, 1e-12);
}

TEST(MotionModelValidation, RejectsNonPositiveAndNonFiniteSpeeds) {
  MotionModel m;
  EXPECT_NO_THROW(validateMotionModel(m, "robot.yaml"));
  m.backwardSpeed = 0.0;
  try {
    validateMotionModel(m, "robot.yaml");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("robot.yaml: motion.backward_speed"), std::string::npos) << e.what();
  }
  m = MotionModel{};
  m.turnLeftSpeed = std::numeric_limits<double>::infinity();
  EXPECT_THROW(validateMotionModel(m), InvalidInput);
  m = MotionModel{};
  m.forwardSpeed = std::nan("");
  const Grid free(centredLattice(5, 5));
  EXPECT_THROW(computeTravelTime(free, Pose2{0.1, 0.1, 0.0}, m), InvalidInput);
}

// Fig. 6.4, right: the robot faces left; the cell above it is reached in 15.5 s (turn right 90 deg,
// 5 cm forward), the cell above-left in 8.2 s (turn right 45 deg, 7.1 cm forward).
TEST(TravelTime, Figure64TurnThenMove) {
  const Grid free(centredLattice(21, 21));
  const TravelTimeField f = computeTravelTime(free, Pose2{0.5, 0.5, kPi});
  ASSERT_TRUE((f.startCell() == Index2(10, 10)).all());
  const TravelCost up = f.costTo(10, 11, kPi / 2);
  EXPECT_NEAR(up.seconds, 15.5, 1e-9);
  EXPECT_NEAR(up.metres, 0.05, 1e-6);
  EXPECT_NEAR(up.radians, kPi / 2, 1e-6);
  EXPECT_NEAR(f.seconds(10, 11, 2), 15.5, 1e-9);
  const double diagonal = f.timeTo(9, 11, 3 * kPi / 4);
  EXPECT_NEAR(diagonal, 7.5 + 0.5 * kSqrt2, 1e-9);
  EXPECT_NEAR(diagonal, 8.2, 0.01);  // as printed in the dissertation
  EXPECT_NEAR(f.timeTo(9, 10, kPi), 0.5, 1e-9);    // straight ahead
  EXPECT_NEAR(f.timeTo(11, 10, kPi), 0.5, 1e-9);   // backwards
  EXPECT_EQ(f.timeTo(10, 10, kPi), 0.0);
  EXPECT_NEAR(f.timeTo(10, 10, 0.0), 30.0, 1e-9);  // turn around in place
}

// Section 6.2.3.1 with the robot at <4.5 m, 3.9 m, 3/2 pi> facing down: 1.5 m straight ahead takes
// 15.0 s; <4.7 m, 3.7 m> facing down again takes 17.8 s (two 45 deg turns and 28 cm diagonally).
TEST(TravelTime, Section6231StraightAheadAndDiagonal) {
  const Grid free(centredLattice(120, 100));
  const TravelTimeField f = computeTravelTime(free, Pose2{4.5, 3.9, -kPi / 2});
  EXPECT_NEAR(f.costTo(Vector2(4.5, 2.4), -kPi / 2).seconds, 15.0, 1e-9);
  EXPECT_NEAR(f.costTo(Vector2(4.5, 2.4), -kPi / 2).metres, 1.5, 1e-5);
  EXPECT_NEAR(f.costTo(Vector2(4.5, 2.4), -kPi / 2).radians, 0.0, 1e-9);
  const double t = f.costTo(Vector2(4.7, 3.7), -kPi / 2).seconds;
  EXPECT_NEAR(t, 15.0 + 4 * 0.5 * kSqrt2, 1e-9);
  EXPECT_NEAR(t, 17.8, 0.05);
}

TEST(TravelTime, StartYawIsNotSnapped) {
  const Grid free(centredLattice(11, 11));
  const double yaw = 10.0 * kPi / 180.0;  // 10 deg off heading 0
  const TravelTimeField f = computeTravelTime(free, Pose2{0.25, 0.25, yaw});
  EXPECT_EQ(f.timeTo(5, 5, yaw), 0.0);                       // stay
  EXPECT_NEAR(f.seconds(5, 5, 0), 10.0 / 6.0, 1e-9);         // turn right 10 deg
  EXPECT_NEAR(f.seconds(5, 5, 1), 35.0 / 6.0, 1e-9);         // turn left 35 deg
  EXPECT_NEAR(f.timeTo(6, 5, 0.0), 10.0 / 6.0 + 0.5, 1e-9);  // then one cell east
  // Ending at yaw 10 deg in the next cell: through heading 0 and back 10 deg.
  EXPECT_NEAR(f.timeTo(6, 5, yaw), 20.0 / 6.0 + 0.5, 1e-9);
}

TEST(TravelTime, FinalYawBetweenHeadingsTurnsExactly) {
  const Grid free(centredLattice(11, 11));
  const TravelTimeField f = computeTravelTime(free, Pose2{0.25, 0.25, 0.0});
  // Three cells east, then 20 deg to the left.
  EXPECT_NEAR(f.timeTo(8, 5, 20.0 * kPi / 180.0), 1.5 + 20.0 / 6.0, 1e-9);
  EXPECT_NEAR(f.costTo(8, 5, 20.0 * kPi / 180.0).radians, 20.0 * kPi / 180.0, 1e-6);
}

TEST(TravelTime, StartOutsideTheGridOrNotFiniteIsInvalidInput) {
  const Grid free(centredLattice(5, 5));
  EXPECT_THROW(computeTravelTime(free, Pose2{3.0, 0.1, 0.0}), InvalidInput);
  EXPECT_THROW(computeTravelTime(free, Pose2{0.1, 0.1, std::nan("")}), InvalidInput);
}

TEST(TravelTime, EnclosedAndBlockedCellsAreUnreachable) {
  Grid blocked(centredLattice(30, 30));
  // A closed square ring around cells 20..24 x 20..24.
  for (int i = 19; i <= 25; ++i) {
    blocked.at(i, 19) = blocked.at(i, 25) = blocked.at(19, i) = blocked.at(25, i) = 1.0f;
  }
  const TravelTimeField f = computeTravelTime(blocked, Pose2{0.25, 0.25, 0.0});
  for (int k = 0; k < kHeadingCount; ++k) {
    EXPECT_EQ(f.seconds(22, 22, k), kInf);
    EXPECT_EQ(f.seconds(19, 22, k), kInf);  // on the ring
  }
  EXPECT_EQ(f.timeTo(22, 22, 0.3), kInf);
  EXPECT_FALSE(f.costTo(22, 22, 0.3).reachable());
  EXPECT_EQ(f.costAnyYaw(25, 25).seconds, kInf);
  EXPECT_EQ(f.costTo(Vector2(10.0, 10.0), 0.0).seconds, kInf);  // outside the grid
  EXPECT_LT(f.timeTo(27, 27, 0.0), kInf);
  const Grid g = f.headingGrid(0);
  EXPECT_TRUE(std::isinf(g.at(22, 22)));
  EXPECT_TRUE(std::isfinite(g.at(27, 27)));
}

TEST(TravelTime, BlockedStartCellStillLetsTheRobotLeave) {
  Grid blocked(centredLattice(10, 10));
  blocked.at(5, 5) = 1.0f;
  const TravelTimeField f = computeTravelTime(blocked, Pose2{0.25, 0.25, 0.0});
  EXPECT_EQ(f.timeTo(5, 5, 0.0), 0.0);
  EXPECT_NEAR(f.timeTo(6, 5, 0.0), 0.5, 1e-9);
}

TEST(TravelTime, DiagonalMoveBetweenTwoBlockedCellsIsForbidden) {
  Grid blocked(centredLattice(10, 10));
  // Cells (5, 4) and (4, 5) blocked: the robot at (4, 4) facing north-east may not slip to (5, 5).
  blocked.at(5, 4) = 1.0f;
  blocked.at(4, 5) = 1.0f;
  const TravelTimeField f = computeTravelTime(blocked, Pose2{0.2, 0.2, kPi / 4}, fastTurns());
  EXPECT_GT(f.timeTo(5, 5, kPi / 4), 0.5 * kSqrt2 + 1e-6);
  // One side free is enough.
  blocked.at(4, 5) = 0.0f;
  const TravelTimeField g = computeTravelTime(blocked, Pose2{0.2, 0.2, kPi / 4}, fastTurns());
  EXPECT_NEAR(g.timeTo(5, 5, kPi / 4), 0.5 * kSqrt2, 1e-6);
}

// A wall at x = 10 cells with one gap at y = 20 cells: with (almost) free turns the time is the
// octile length through the gap; closing the gap makes the far side unreachable.
TEST(TravelTime, WallWithGapForcesTheAnalyticDetour) {
  Grid blocked(centredLattice(30, 30));
  for (int iy = 0; iy < 30; ++iy)
    if (iy != 20) blocked.at(10, iy) = 1.0f;
  const Pose2 start{0.1, 0.1, 0.0};  // cell (2, 2)
  const TravelTimeField f = computeTravelTime(blocked, start, fastTurns());
  // (2,2) -> (10,20): 8 diagonal + 10 straight cells; (10,20) -> (18,2) the same.
  const double cells = 2.0 * (10.0 + 8.0 * kSqrt2);
  EXPECT_NEAR(f.timeTo(18, 2, 0.0), cells * 0.05 / 0.1, 1e-6);
  EXPECT_NEAR(f.costTo(18, 2, 0.0).metres, cells * 0.05, 1e-4);
  // Without the wall it is 16 cells straight ahead.
  const TravelTimeField open = computeTravelTime(Grid(blocked.geometry()), start, fastTurns());
  EXPECT_NEAR(open.timeTo(18, 2, 0.0), 16 * 0.5, 1e-6);

  // With the B21r's slow turns the path still goes through the gap: turning costs >= 4 * 7.5 s
  // (towards the gap and back, then down and east again) on top of the driving time.
  const TravelTimeField b21r = computeTravelTime(blocked, start);
  EXPECT_GE(b21r.timeTo(18, 2, 0.0), cells * 0.5 + 4 * 7.5 - 1e-6);
  EXPECT_LT(b21r.timeTo(18, 2, 0.0), kInf);

  blocked.at(10, 20) = 1.0f;
  const TravelTimeField closed = computeTravelTime(blocked, start);
  EXPECT_EQ(closed.timeTo(18, 2, 0.0), kInf);
  EXPECT_LT(closed.timeTo(8, 25, 0.0), kInf);
}

// Independent reference: Bellman-Ford style relaxation to a fixed point over the same lattice.
std::vector<double> referenceTimes(const Grid& blocked, Index2 startCell, double startYaw, const MotionModel& m) {
  const GridGeometry& g = blocked.geometry();
  const int w = g.width, h = g.height;
  std::vector<double> t(g.cellCount() * 8, kInf);
  const auto id = [&](int x, int y, int k) { return (static_cast<std::size_t>(y) * w + x) * 8 + k; };
  for (int k = 0; k < 8; ++k) t[id(startCell.x(), startCell.y(), k)] = fastestTurn(startYaw, headingYaw(k), m).seconds;
  const auto isBlocked = [&](int x, int y) { return blocked.at(x, y) != 0.0f; };
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int k = 0; k < 8; ++k) {
          const double d = t[id(x, y, k)];
          if (d == kInf) continue;
          const auto update = [&](std::size_t s, double v) {
            if (v < t[s] - 1e-12) {
              t[s] = v;
              changed = true;
            }
          };
          update(id(x, y, (k + 1) % 8), d + (kPi / 4) / m.turnLeftSpeed);
          update(id(x, y, (k + 7) % 8), d + (kPi / 4) / m.turnRightSpeed);
          const Index2 st = headingStep(k);
          const double len = (k % 2 == 0 ? 1.0 : kSqrt2) * g.resolution;
          for (int dir : {1, -1}) {
            const int sx = dir * st.x(), sy = dir * st.y();
            const int nx = x + sx, ny = y + sy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h || isBlocked(nx, ny)) continue;
            if (sx != 0 && sy != 0 && isBlocked(x + sx, y) && isBlocked(x, y + sy)) continue;
            update(id(nx, ny, k), d + len / (dir > 0 ? m.forwardSpeed : m.backwardSpeed));
          }
        }
  }
  return t;
}

TEST(TravelTime, MatchesBruteForceRelaxationOnRandomObstacles) {
  std::mt19937 rng(7);
  std::bernoulli_distribution obstacle(0.25);
  MotionModel m;
  m.forwardSpeed = 0.12;
  m.backwardSpeed = 0.07;  // asymmetric on purpose
  m.turnLeftSpeed = 0.2;
  m.turnRightSpeed = 0.35;
  for (int trial = 0; trial < 5; ++trial) {
    Grid blocked(centredLattice(14, 11));
    for (float& v : blocked.data()) v = obstacle(rng) ? 1.0f : 0.0f;
    const double yaw = std::uniform_real_distribution<double>(-kPi, kPi)(rng);
    const Pose2 start{0.3, 0.25, yaw};
    TravelTimePlanner planner;
    const TravelTimeField f = planner.compute(blocked, start, m);
    const std::vector<double> ref = referenceTimes(blocked, f.startCell(), yaw, m);
    int reachable = 0;
    for (int y = 0; y < 11; ++y)
      for (int x = 0; x < 14; ++x)
        for (int k = 0; k < 8; ++k) {
          const double r = ref[(static_cast<std::size_t>(y) * 14 + x) * 8 + k];
          const double d = f.seconds(x, y, k);
          if (r == kInf) {
            EXPECT_EQ(d, kInf) << x << "," << y << "," << k;
          } else {
            ++reachable;
            EXPECT_NEAR(d, r, 1e-9) << x << "," << y << "," << k;
          }
        }
    EXPECT_GT(reachable, 8);
    EXPECT_EQ(planner.settledStates(), static_cast<std::size_t>(reachable));
  }
}

// Mirroring the world across a vertical line mirrors the times (heading k <-> 4 - k), with equal
// left and right turn speeds.
TEST(TravelTime, MirrorSymmetry) {
  std::mt19937 rng(3);
  std::bernoulli_distribution obstacle(0.2);
  const int w = 17, h = 13;
  Grid blocked(centredLattice(w, h));
  Grid mirrored(centredLattice(w, h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = obstacle(rng) ? 1.0f : 0.0f;
      blocked.at(x, y) = v;
      mirrored.at(w - 1 - x, y) = v;
    }
  const double yaw = 0.4;
  const TravelTimeField a = computeTravelTime(blocked, Pose2{0.15, 0.3, yaw});
  const TravelTimeField b = computeTravelTime(mirrored, Pose2{(w - 1 - 3) * 0.05, 0.3, kPi - yaw});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 8; ++k) {
        const double ta = a.seconds(x, y, k);
        const double tb = b.seconds(w - 1 - x, y, (4 - k + 8) % 8);
        if (ta == kInf) EXPECT_EQ(tb, kInf);
        else EXPECT_NEAR(ta, tb, 1e-9);
      }
}

TEST(TravelTime, NeverFasterThanTheStraightLine) {
  const Grid free(centredLattice(40, 40));
  const TravelTimeField f = computeTravelTime(free, Pose2{1.0, 1.0, 0.3});
  for (int y = 0; y < 40; y += 3)
    for (int x = 0; x < 40; x += 3) {
      const double dist = (Vector2(x * 0.05, y * 0.05) - Vector2(1.0, 1.0)).norm();
      EXPECT_GE(f.costAnyYaw(x, y).seconds, dist / 0.1 - 1e-9);
      EXPECT_GE(f.timeTo(x, y, -1.0), f.costAnyYaw(x, y).seconds - 1e-12);
    }
}

TEST(TravelTime, PlannerReuseGivesIdenticalResults) {
  Grid blocked(centredLattice(25, 20));
  for (int y = 3; y < 17; ++y) blocked.at(12, y) = 1.0f;
  TravelTimePlanner planner;
  TravelTimeField reused;
  planner.compute(Grid(centredLattice(40, 40)), Pose2{0.5, 0.5, 1.0}, MotionModel{}, reused);  // warm up larger
  planner.compute(blocked, Pose2{0.2, 0.5, -2.0}, MotionModel{}, reused);
  const TravelTimeField fresh = computeTravelTime(blocked, Pose2{0.2, 0.5, -2.0});
  ASSERT_TRUE(reused.geometry() == fresh.geometry());
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 25; ++x)
      for (int k = 0; k < 8; ++k) EXPECT_EQ(reused.seconds(x, y, k), fresh.seconds(x, y, k));
}

TEST(TravelTime, ABoundedRunIntoAReusedFieldResetsWhatTheLastRunReached) {
  Grid blocked(centredLattice(30, 30));
  for (int y = 5; y < 25; ++y) blocked.at(15, y) = 1.0f;
  TravelTimePlanner planner;
  TravelTimeField reused;
  planner.compute(blocked, Pose2{1.2, 1.2, 0.0}, MotionModel{}, reused);  // complete, from the right
  planner.computeUpTo(blocked, Pose2{0.2, 0.3, 1.0}, MotionModel{}, 6.0, reused);
  TravelTimePlanner other;
  TravelTimeField fresh;
  other.computeUpTo(blocked, Pose2{0.2, 0.3, 1.0}, MotionModel{}, 6.0, fresh);
  int reached = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 30; ++x)
      for (int k = 0; k < 8; ++k) {
        ASSERT_EQ(reused.seconds(x, y, k), fresh.seconds(x, y, k)) << x << " " << y << " " << k;
        reached += fresh.seconds(x, y, k) < kInf ? 1 : 0;
      }
  EXPECT_GT(reached, 0);
  EXPECT_LT(reached, 30 * 30 * 8 / 4);  // the second run reached a small part only
  EXPECT_EQ(planner.settledStates(), other.settledStates());
}

TEST(TravelTime, ARestartOnTheLastMaskEqualsARunWithIt) {
  Grid blocked(centredLattice(30, 24));
  for (int y = 4; y < 20; ++y) blocked.at(12, y) = 1.0f;
  TravelTimePlanner planner;
  TravelTimeField restarted;
  EXPECT_THROW(planner.restartUpTo(Pose2{0.3, 0.3, 0.0}, MotionModel{}, 5.0, restarted), PreconditionError);
  planner.computeUpTo(blocked, Pose2{1.2, 0.9, 0.0}, MotionModel{}, kInf, restarted);
  planner.restartUpTo(Pose2{0.3, 0.4, 2.0}, MotionModel{}, 12.0, restarted);
  TravelTimeField fresh;
  TravelTimePlanner().computeUpTo(blocked, Pose2{0.3, 0.4, 2.0}, MotionModel{}, 12.0, fresh);
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 30; ++x)
      for (int k = 0; k < 8; ++k) ASSERT_EQ(restarted.seconds(x, y, k), fresh.seconds(x, y, k));
  EXPECT_EQ(restarted.exactUpTo(), 12.0);
  EXPECT_TRUE(planner.blocked(12, 10));
  EXPECT_FALSE(planner.blocked(11, 10));
  EXPECT_TRUE(planner.blocked(-1, 0));  // outside the grid
  EXPECT_THROW(planner.restartUpTo(Pose2{9.0, 0.4, 2.0}, MotionModel{}, 12.0, restarted), InvalidInput);
}

TEST(TravelTime, ARunStopsAtItsLimitOnlyWhileAStateIsLeftToSettle) {
  const Grid free(centredLattice(8, 6));
  const TravelTimeField full = computeTravelTime(free, Pose2{0.1, 0.1, 0.0});
  ASSERT_TRUE(full.complete());
  const double latest = full.latestSettled();
  EXPECT_GT(latest, 0.0);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x)
      for (int k = 0; k < 8; ++k) EXPECT_LE(full.seconds(x, y, k), latest);
  TravelTimePlanner planner;
  TravelTimeField part;
  planner.computeUpTo(free, Pose2{0.1, 0.1, 0.0}, MotionModel{}, latest, part);
  EXPECT_TRUE(part.complete());  // exhausted at the latest time: complete, as the field of compute()
  planner.computeUpTo(free, Pose2{0.1, 0.1, 0.0}, MotionModel{}, 0.5 * latest, part);
  EXPECT_FALSE(part.complete());
  EXPECT_LE(part.latestSettled(), 0.5 * latest);
}

TEST(TravelTime, BoundedRunsAreExactUpToTheirLimitAndResumeToTheCompleteField) {
  std::mt19937 rng(11);
  std::bernoulli_distribution obstacle(0.06);
  MotionModel m;
  m.backwardSpeed = 0.06;  // asymmetric on purpose
  m.turnRightSpeed = 0.15;
  const int W = 60, H = 50;  // 3 m x 2.5 m: the far corners take longer than the largest limit
  Grid blocked(centredLattice(W, H));
  for (float& v : blocked.data()) v = obstacle(rng) ? 1.0f : 0.0f;
  for (int y = 15; y <= 21; ++y)
    for (int x = 19; x <= 25; ++x) blocked.at(x, y) = 0.0f;  // room around the start
  const Pose2 start{1.1, 0.9, 0.7};
  const TravelTimeField full = computeTravelTime(blocked, start, m);
  EXPECT_TRUE(full.complete());
  for (const double limit : {0.0, 3.0, 17.5, 30.0}) {
    TravelTimePlanner planner;
    TravelTimeField part;
    planner.computeUpTo(blocked, start, m, limit, part);
    EXPECT_EQ(part.exactUpTo(), limit);
    EXPECT_FALSE(part.complete());
    int exact = 0, later = 0;
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x) {
        for (int k = 0; k < 8; ++k) {
          const double t = full.seconds(x, y, k);
          if (t <= limit) {
            ++exact;
            EXPECT_EQ(part.seconds(x, y, k), t);
            EXPECT_EQ(part.cost(x, y, k).metres, full.cost(x, y, k).metres);
          } else {
            ++later;
            EXPECT_GT(part.seconds(x, y, k), limit);  // an upper bound or +inf
          }
        }
        // A cell's cost with its final turn is exact when it is within the limit.
        const TravelCost c = part.costTo(x, y, 0.3);
        if (c.seconds <= limit) {
          EXPECT_EQ(c.seconds, full.costTo(x, y, 0.3).seconds);
        } else {
          EXPECT_GT(full.costTo(x, y, 0.3).seconds, limit);
        }
      }
    EXPECT_GT(later, 0);
    if (limit >= 3.0) {
      EXPECT_GE(exact, 1);  // the start cell turning to its nearest heading
    }
    if (limit >= 17.5) {
      EXPECT_GT(exact, 100);
    }
    planner.resume(limit + 0.5, part);
    EXPECT_EQ(part.exactUpTo(), limit + 0.5);
    planner.resume(limit, part);  // an earlier limit changes nothing
    EXPECT_EQ(part.exactUpTo(), limit + 0.5);
    planner.resume(kInf, part);
    EXPECT_TRUE(part.complete());
    for (int y = 0; y < H; ++y)
      for (int x = 0; x < W; ++x)
        for (int k = 0; k < 8; ++k) {
          ASSERT_EQ(part.seconds(x, y, k), full.seconds(x, y, k));
          ASSERT_EQ(part.cost(x, y, k).radians, full.cost(x, y, k).radians);
        }
  }
  TravelTimePlanner planner;
  TravelTimeField a, b;
  planner.computeUpTo(blocked, start, m, 5.0, a);
  EXPECT_THROW(planner.resume(10.0, b), PreconditionError);  // not the field of the last run
  EXPECT_THROW(planner.computeUpTo(blocked, start, m, std::nan(""), a), InvalidInput);
}

TEST(TravelTime, CostGridsUseEachCellsRequiredYaw) {
  const Grid free(centredLattice(11, 11));
  const TravelTimeField f = computeTravelTime(free, Pose2{0.25, 0.25, 0.0});
  Grid yaw(free.geometry(), std::numeric_limits<float>::quiet_NaN());
  yaw.at(8, 5) = 0.0f;
  yaw.at(7, 5) = static_cast<float>(kPi / 2);
  const TravelCostGrids c = f.costGrids(yaw);
  EXPECT_NEAR(c.seconds.at(8, 5), 1.5, 1e-5);
  EXPECT_NEAR(c.seconds.at(7, 5), 1.0 + 15.0, 1e-5);
  EXPECT_NEAR(c.radians.at(7, 5), kPi / 2, 1e-5);
  EXPECT_NEAR(c.seconds.at(5, 8), f.costAnyYaw(5, 8).seconds, 1e-5);  // NaN: any yaw
  EXPECT_NEAR(c.metres.at(8, 5), 0.15, 1e-6);
  const Grid t0 = f.timeGrid(0.0);
  EXPECT_NEAR(t0.at(8, 5), 1.5, 1e-5);
  Grid wrong(centredLattice(10, 11));
  EXPECT_THROW(f.costGrids(wrong), PreconditionError);
}

}  // namespace
}  // namespace arplace
