// A map's cells on an ARPlace's cells (grid/occupancy_map.hpp): analytic cases of equal, coarser,
// finer, shifted and rotated lattices; the property that a wall never vanishes and never spreads
// beyond one world cell; growOccupancy against its brute-force definition.
#include "arplace/grid/occupancy_map.hpp"

#include "arplace/base/error.hpp"
#include "support/errors.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace arplace {
namespace occupancy_map_test {  // named: the unity build puts several test files in one unit

using test::makeGeometry;

OccupancyMap emptyMap(int width, int height, double resolution, Pose2 origin = {}) {
  OccupancyMap m;
  m.width = width;
  m.height = height;
  m.resolution = resolution;
  m.origin = origin;
  m.cells.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0);
  return m;
}

void setCell(OccupancyMap& m, int ix, int iy, std::int8_t v) {
  m.cells[static_cast<std::size_t>(iy) * static_cast<std::size_t>(m.width) + static_cast<std::size_t>(ix)] = v;
}

int countAtLeast(const Grid& g, float level) {
  int n = 0;
  for (const float v : g.data()) n += v >= level ? 1 : 0;
  return n;
}

TEST(OccupancyMapResample, EqualLatticesCopyTheValuesAndUnknownCountsAsAsked) {
  OccupancyMap m = emptyMap(4, 3, 0.05, Pose2{-0.1, 0.2, 0.0});
  setCell(m, 1, 2, 100);
  setCell(m, 3, 0, 40);
  setCell(m, 0, 0, OccupancyMap::kUnknownCell);
  const GridGeometry world = makeGeometry(-0.1, 0.2, 0.05, 4, 3);
  const Grid occupied = resampleOccupancy(m, UnknownCells::Occupied, world);
  EXPECT_EQ(occupied.at(1, 2), 1.0f);
  EXPECT_FLOAT_EQ(occupied.at(3, 0), 0.4f);
  EXPECT_EQ(occupied.at(0, 0), 1.0f);
  EXPECT_EQ(countAtLeast(occupied, 0.01f), 3);  // touching neighbours take nothing
  EXPECT_EQ(resampleOccupancy(m, UnknownCells::Free, world).at(0, 0), 0.0f);
}

TEST(OccupancyMapResample, CoarserAndFinerMapsKeepEveryOccupiedCell) {
  // A 10 cm map cell covers four 5 cm world cells.
  OccupancyMap coarse = emptyMap(3, 3, 0.10);
  setCell(coarse, 1, 1, 100);
  const Grid a = resampleOccupancy(coarse, UnknownCells::Free, makeGeometry(0.0, 0.0, 0.05, 6, 6));
  EXPECT_EQ(countAtLeast(a, 1.0f), 4);
  for (int iy = 2; iy < 4; ++iy)
    for (int ix = 2; ix < 4; ++ix) EXPECT_EQ(a.at(ix, iy), 1.0f);
  // One occupied 1 cm cell of a fine map makes its whole 5 cm world cell occupied.
  OccupancyMap fine = emptyMap(30, 30, 0.01);
  setCell(fine, 12, 27, 100);
  const Grid b = resampleOccupancy(fine, UnknownCells::Free, makeGeometry(0.0, 0.0, 0.05, 6, 6));
  EXPECT_EQ(countAtLeast(b, 1.0f), 1);
  EXPECT_EQ(b.at(2, 5), 1.0f);
}

TEST(OccupancyMapResample, AShiftedLatticeThickensAWallByOneCellAndTheOutsideIsUnknown) {
  // The map is shifted by half a world cell: its occupied cell straddles two world cells along x
  // and two along y.
  OccupancyMap m = emptyMap(4, 4, 0.05, Pose2{0.025, 0.025, 0.0});
  setCell(m, 1, 1, 100);
  const GridGeometry world = makeGeometry(0.0, 0.0, 0.05, 6, 6);
  const Grid free = resampleOccupancy(m, UnknownCells::Free, world);
  EXPECT_EQ(countAtLeast(free, 1.0f), 4);
  for (const auto& [ix, iy] : {std::pair{1, 1}, {2, 1}, {1, 2}, {2, 2}}) EXPECT_EQ(free.at(ix, iy), 1.0f);
  // With unknown occupied, every world cell that reaches beyond the map ([0.025, 0.225] m on both
  // axes) is occupied: all but the inner 3 x 3, of which the 4 wall cells are occupied too.
  const Grid occupied = resampleOccupancy(m, UnknownCells::Occupied, world);
  EXPECT_EQ(countAtLeast(occupied, 1.0f), 36 - 9 + 4);
  EXPECT_EQ(occupied.at(3, 3), 0.0f);
}

TEST(OccupancyMapResample, AQuarterTurnMapsCellsExactly) {
  // yaw pi/2 about the origin: map cell (i, j) covers world x in [-(j + 1), -j] r, y in [i, i + 1] r.
  OccupancyMap m = emptyMap(5, 5, 0.05, Pose2{0.0, 0.0, kPi / 2.0});
  setCell(m, 2, 1, 100);
  const Grid g = resampleOccupancy(m, UnknownCells::Free, makeGeometry(-0.5, -0.5, 0.05, 20, 20));
  EXPECT_EQ(countAtLeast(g, 1.0f), 1);
  EXPECT_EQ(g.at(8, 12), 1.0f);  // x in [-0.10, -0.05], y in [0.10, 0.15]
  const std::array<double, 4> box = mapExtent(m);
  EXPECT_NEAR(box[0], -0.25, 1e-12);
  EXPECT_NEAR(box[1], 0.0, 1e-12);
  EXPECT_NEAR(box[2], 0.0, 1e-12);
  EXPECT_NEAR(box[3], 0.25, 1e-12);
}

TEST(OccupancyMapResample, AtAnyYawAndShiftAWallNeitherVanishesNorSpreads) {
  // Property over random poses and resolutions: every world cell whose centre lies in an occupied
  // map cell is occupied, and no world cell farther than its own diagonal from every occupied
  // map cell is.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> yaw(-kPi, kPi), shift(-0.05, 0.05), res(0.02, 0.08);
  for (int trial = 0; trial < 20; ++trial) {
    OccupancyMap m = emptyMap(12, 10, res(rng), Pose2{shift(rng), shift(rng), yaw(rng)});
    std::vector<std::pair<int, int>> walls;
    for (int k = 0; k < 8; ++k) {
      const int ix = static_cast<int>(rng() % 12), iy = static_cast<int>(rng() % 10);
      setCell(m, ix, iy, 100);
      walls.emplace_back(ix, iy);
    }
    const GridGeometry world = makeGeometry(-1.0, -1.0, 0.05, 40, 40);
    const Grid g = resampleOccupancy(m, UnknownCells::Free, world);
    for (int iy = 0; iy < world.height; ++iy) {
      for (int ix = 0; ix < world.width; ++ix) {
        const Vector2 c = world.cellCentre(ix, iy);
        const Vector2 u = m.origin.inverse().transformPoint(c) / m.resolution;  // map-cell units
        double nearest = 1e9;
        bool inside = false;
        for (const auto& [wx, wy] : walls) {
          const double gx = std::max({wx - u.x(), u.x() - (wx + 1.0), 0.0}) * m.resolution;
          const double gy = std::max({wy - u.y(), u.y() - (wy + 1.0), 0.0}) * m.resolution;
          nearest = std::min(nearest, std::hypot(gx, gy));
          inside = inside || (gx == 0.0 && gy == 0.0);
        }
        if (inside) {
          EXPECT_EQ(g.at(ix, iy), 1.0f) << "trial " << trial << " cell " << ix << ", " << iy;
        }
        if (nearest > world.resolution * std::sqrt(0.5) + 1e-9) {
          EXPECT_EQ(g.at(ix, iy), 0.0f) << "trial " << trial << " cell " << ix << ", " << iy;
        }
      }
    }
  }
}

TEST(OccupancyMapResample, InvalidMapsAreRefusedNamingTheField) {
  OccupancyMap m = emptyMap(2, 2, 0.05);
  m.cells[3] = 101;
  EXPECT_NE(test::messageOf([&] { validateOccupancyMap(m, "office.yaml"); })
                .find("office.yaml: map.cells: value 101 at cell (1, 1) is neither -1 nor 0..100"),
            std::string::npos);
  m.cells.pop_back();
  EXPECT_NE(test::messageOf([&] { validateOccupancyMap(m, "office.yaml"); }).find("3 values for 2 x 2 cells"),
            std::string::npos);
  m = emptyMap(2, 2, 0.0);
  EXPECT_NE(test::messageOf([&] { validateOccupancyMap(m, "o.yaml"); }).find("o.yaml: map.resolution"), std::string::npos);
  EXPECT_THROW(resampleOccupancy(m, UnknownCells::Free, makeGeometry(0, 0, 0.05, 2, 2)), PreconditionError);
}

// growOccupancy's definition, cell by cell.
Grid grownByDefinition(const Grid& in, double radius) {
  const GridGeometry& g = in.geometry();
  Grid out = in;
  for (int cy = 0; cy < g.height; ++cy)
    for (int cx = 0; cx < g.width; ++cx)
      for (int dy = 0; dy < g.height; ++dy)
        for (int dx = 0; dx < g.width; ++dx) {
          const double gx = std::max(std::abs(dx - cx) - 0.5, 0.0) * g.resolution;
          const double gy = std::max(std::abs(dy - cy) - 0.5, 0.0) * g.resolution;
          if (std::hypot(gx, gy) < radius) out.at(cx, cy) = std::max(out.at(cx, cy), in.at(dx, dy));
        }
  return out;
}

TEST(OccupancyMapGrow, EqualsItsDefinitionOnRandomGrids) {
  std::mt19937 rng(3);
  const float levels[] = {0.0f, 0.0f, 0.0f, 0.3f, 0.7f, 1.0f};
  for (const double radius : {0.0, 0.04, 0.05, 0.12, 0.25}) {
    Grid in(makeGeometry(0.0, 0.0, 0.05, 23, 17));
    for (float& v : in.data()) v = levels[rng() % 6];
    EXPECT_EQ(maxAbsDifference(growOccupancy(in, radius), grownByDefinition(in, radius)), 0.0) << radius;
  }
}

TEST(OccupancyMapGrow, OneCellGrowsIntoTheDiscOfTheRobot) {
  Grid in(makeGeometry(0.0, 0.0, 0.05, 21, 21));
  in.at(10, 10) = 1.0f;
  const Grid out = growOccupancy(in, 0.25);
  // Cells whose centre is within 0.25 m of the 5 cm square: |d| up to 5 along an axis (4.5 cells
  // of gap < 5), diagonals while (|dx| - 0.5)^2 + (|dy| - 0.5)^2 < 25.
  EXPECT_EQ(out.at(15, 10), 1.0f);
  EXPECT_EQ(out.at(16, 10), 0.0f);
  EXPECT_EQ(out.at(14, 14), 1.0f);  // 3.5^2 + 3.5^2 = 24.5 < 25
  EXPECT_EQ(out.at(15, 14), 0.0f);  // 4.5^2 + 3.5^2 = 32.5
  EXPECT_THROW(growOccupancy(in, -1.0), PreconditionError);
}

}  // namespace occupancy_map_test
}  // namespace arplace
