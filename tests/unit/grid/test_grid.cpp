#include "arplace/grid/grid.hpp"

#include "arplace/base/error.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace arplace {
namespace {

using test::makeGeometry;

TEST(GridGeometry, CellCentreAndCellOfAreConsistent) {
  const GridGeometry g = makeGeometry(-1.0, 0.5, 0.1, 20, 10);
  EXPECT_NEAR(g.cellCentre(0, 0).x(), -0.95, 1e-12);
  EXPECT_NEAR(g.cellCentre(0, 0).y(), 0.55, 1e-12);
  EXPECT_NEAR(g.cellCentre(19, 9).x(), 0.95, 1e-12);
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      const auto c = g.cellOf(g.cellCentre(ix, iy));
      ASSERT_TRUE(c.has_value());
      EXPECT_EQ((*c)(0), ix);
      EXPECT_EQ((*c)(1), iy);
    }
  EXPECT_EQ(g.linearIndex(3, 2), 2u * 20u + 3u);
  EXPECT_EQ(g.cellCount(), 200u);
  EXPECT_NEAR(g.upperCorner().x(), 1.0, 1e-12);
  EXPECT_NEAR(g.upperCorner().y(), 1.5, 1e-12);
}

TEST(GridGeometry, CellOfIsHalfOpenAndRejectsOutside) {
  const GridGeometry g = makeGeometry(0.0, 0.0, 0.5, 4, 2);
  ASSERT_TRUE(g.cellOf(Vector2(0.0, 0.0)).has_value());  // lower corner belongs to cell (0, 0)
  EXPECT_EQ((*g.cellOf(Vector2(0.5, 0.0)))(0), 1);        // a cell's lower edge belongs to it
  EXPECT_FALSE(g.cellOf(Vector2(2.0, 0.1)).has_value());  // upper edge of the grid is outside
  EXPECT_FALSE(g.cellOf(Vector2(-1e-12, 0.1)).has_value());
  EXPECT_FALSE(g.cellOf(Vector2(0.1, 1.0)).has_value());
  EXPECT_FALSE(g.cellOf(Vector2(std::nan(""), 0.1)).has_value());
  EXPECT_FALSE(g.cellOf(Vector2(1e300, 0.1)).has_value());
}

TEST(GridGeometry, CoveringAlignsToTheOriginLattice) {
  const GridGeometry g = GridGeometry::covering(0.0, 0.0, 2.0, 2.0, 0.05);
  EXPECT_EQ(g.width, 40);  // 2.0 / 0.05 must not round up to 41
  EXPECT_EQ(g.height, 40);
  EXPECT_EQ(g.origin.x(), 0.0);

  const GridGeometry h = GridGeometry::covering(-0.33, 0.3, 0.71, 0.9, 0.1);
  EXPECT_NEAR(h.origin.x(), -0.4, 1e-12);
  EXPECT_NEAR(h.origin.y(), 0.3, 1e-12);  // 0.3 / 0.1 = 2.9999999999999996 must floor to 3
  EXPECT_EQ(h.width, 12);                 // [-0.4, 0.8)
  EXPECT_EQ(h.height, 6);                 // [0.3, 0.9)
  // (0, 0) is a lattice corner: the origin is an integer number of cells from it.
  EXPECT_NEAR(h.origin.x() / 0.1, std::round(h.origin.x() / 0.1), 1e-9);

  // The covered box is contained.
  EXPECT_LE(h.origin.x(), -0.33);
  EXPECT_GE(h.upperCorner().x(), 0.71);
  EXPECT_LE(h.origin.y(), 0.3 + 1e-12);
  EXPECT_GE(h.upperCorner().y(), 0.9 - 1e-12);

  const GridGeometry point = GridGeometry::covering(0.3, 0.3, 0.3, 0.3, 0.1);
  EXPECT_EQ(point.width, 1);
  EXPECT_EQ(point.height, 1);
}

TEST(GridGeometry, CoveringRejectsBadArguments) {
  EXPECT_THROW(GridGeometry::covering(0, 0, 1, 1, 0.0), PreconditionError);
  EXPECT_THROW(GridGeometry::covering(0, 0, 1, 1, -0.1), PreconditionError);
  EXPECT_THROW(GridGeometry::covering(1, 0, 0, 1, 0.1), PreconditionError);
  EXPECT_THROW(GridGeometry::covering(0, 0, std::nan(""), 1, 0.1), PreconditionError);
  EXPECT_THROW(GridGeometry::covering(0, 0, 1, std::numeric_limits<double>::infinity(), 0.1), PreconditionError);
}

TEST(GridGeometry, EqualityToleratesRoundOffOnly) {
  GridGeometry a = makeGeometry(0.1, 0.2, 0.05, 3, 4);
  GridGeometry b = a;
  b.origin.x() += 1e-15;
  EXPECT_TRUE(a == b);
  b.origin.x() += 1e-6;
  EXPECT_FALSE(a == b);
  GridGeometry c = a;
  c.width = 4;
  EXPECT_FALSE(a == c);
}

TEST(Grid, ConstructFillReset) {
  Grid g(makeGeometry(0, 0, 1, 3, 2), 1.5f);
  EXPECT_EQ(g.data().size(), 6u);
  for (float v : g.data()) EXPECT_EQ(v, 1.5f);
  g.at(2, 1) = 7.0f;
  EXPECT_EQ(g.data()[5], 7.0f);
  g.fill(0.25f);
  EXPECT_EQ(g.at(2, 1), 0.25f);
  const float* before = g.data().data();
  g.reset(makeGeometry(0, 0, 1, 2, 2), 3.0f);  // shrinking reuses the buffer
  EXPECT_EQ(g.data().data(), before);
  EXPECT_EQ(g.width(), 2);
  for (float v : g.data()) EXPECT_EQ(v, 3.0f);
  EXPECT_THROW(g.reset(makeGeometry(0, 0, 1, -1, 2)), PreconditionError);
  EXPECT_THROW(g.reset(makeGeometry(0, 0, 0.0, 1, 2)), PreconditionError);
}

TEST(Grid, ArgmaxTiesGoToFirstRowMajorAndNanIsIgnored) {
  Grid g(makeGeometry(0, 0, 1, 4, 3), 0.0f);
  g.at(2, 1) = 5.0f;
  g.at(1, 2) = 5.0f;
  g.at(3, 0) = 4.0f;
  g.at(0, 0) = std::nanf("");
  CellValue m = argmax(g);
  ASSERT_TRUE(m.valid());
  EXPECT_EQ(m.ix, 2);
  EXPECT_EQ(m.iy, 1);
  EXPECT_EQ(m.value, 5.0f);

  Grid allNan(makeGeometry(0, 0, 1, 2, 2), std::nanf(""));
  EXPECT_FALSE(argmax(allNan).valid());
  EXPECT_FALSE(argmax(Grid()).valid());

  Grid minusInf(makeGeometry(0, 0, 1, 2, 2), -std::numeric_limits<float>::infinity());
  m = argmax(minusInf);
  ASSERT_TRUE(m.valid());
  EXPECT_EQ(m.ix, 0);
  EXPECT_EQ(m.iy, 0);
}

TEST(Grid, DepthInsideIsTheChamferDistanceToTheNearestCellBelowTheLevel) {
  // A 7 x 5 region of 1 inside a 9 x 7 grid of 0; one NaN hole at (3, 3).
  Grid g(makeGeometry(0, 0, 1, 9, 7), 0.0f);
  for (int iy = 1; iy <= 5; ++iy)
    for (int ix = 1; ix <= 7; ++ix) g.at(ix, iy) = 1.0f;
  g.at(3, 3) = std::nanf("");
  const std::vector<float> d = depthInside(g, 1.0f);
  const auto at = [&](int ix, int iy) { return d[static_cast<std::size_t>(iy * 9 + ix)]; };
  EXPECT_EQ(at(0, 0), 0.0f);  // below the level
  EXPECT_EQ(at(3, 3), 0.0f);  // NaN counts as below
  EXPECT_FLOAT_EQ(at(1, 1), 1.0f);
  EXPECT_FLOAT_EQ(at(2, 2), std::sqrt(2.0f));  // diagonal to the hole
  EXPECT_FLOAT_EQ(at(6, 3), 2.0f);   // two straight steps from the right border of the region
  EXPECT_FLOAT_EQ(at(5, 3), 2.0f);   // two steps from the hole
  EXPECT_FLOAT_EQ(at(6, 2), 2.0f);
  // The region touching the grid's rim: the outside counts as below.
  Grid full(makeGeometry(0, 0, 1, 5, 5), 2.0f);
  const std::vector<float> f = depthInside(full, 2.0f);
  EXPECT_FLOAT_EQ(f[0], 1.0f);
  EXPECT_FLOAT_EQ(f[2 * 5 + 2], 3.0f);
  EXPECT_FLOAT_EQ(f[1 * 5 + 2], 2.0f);
  // A lower level takes in more cells.
  EXPECT_GT(depthInside(g, 0.0f)[static_cast<std::size_t>(1 * 9 + 1)], 1.0f);
}

TEST(Grid, ArgmaxDeepestPicksTheCentreOfAPlateauAndEqualsArgmaxForAUniqueMaximum) {
  Grid g(makeGeometry(0, 0, 1, 10, 8), 0.2f);
  for (int iy = 2; iy <= 6; ++iy)
    for (int ix = 1; ix <= 5; ++ix) g.at(ix, iy) = 1.0f;  // a 5 x 5 plateau, centre (3, 4)
  const CellValue first = argmax(g);
  EXPECT_EQ(first.ix, 1);
  EXPECT_EQ(first.iy, 2);
  const CellValue deep = argmaxDeepest(g);
  EXPECT_EQ(deep.ix, 3);
  EXPECT_EQ(deep.iy, 4);
  EXPECT_EQ(deep.value, 1.0f);
  // A unique maximum elsewhere wins whatever the plateau.
  g.at(8, 7) = 1.5f;
  const CellValue unique = argmaxDeepest(g);
  EXPECT_EQ(unique.ix, 8);
  EXPECT_EQ(unique.iy, 7);
  // Equally deep ties go to row-major order: two separate 3 x 3 plateaus.
  Grid two(makeGeometry(0, 0, 1, 9, 5), 0.0f);
  for (int iy = 1; iy <= 3; ++iy)
    for (int ix : {1, 2, 3, 5, 6, 7}) two.at(ix, iy) = 1.0f;
  const CellValue t = argmaxDeepest(two);
  EXPECT_EQ(t.ix, 2);
  EXPECT_EQ(t.iy, 2);
  EXPECT_FALSE(argmaxDeepest(Grid()).valid());
  Grid allNan(makeGeometry(0, 0, 1, 2, 2), std::nanf(""));
  EXPECT_FALSE(argmaxDeepest(allNan).valid());
}

TEST(Grid, DeepestOfChecksItsCandidates) {
  Grid g(makeGeometry(0, 0, 1, 3, 3), 1.0f);
  g.at(0, 0) = 0.0f;
  const std::vector<std::size_t> none;
  EXPECT_THROW(deepestOf(g, 1.0f, none), PreconditionError);
  const std::vector<std::size_t> below{0};
  EXPECT_THROW(deepestOf(g, 1.0f, below), PreconditionError);
  const std::vector<std::size_t> outside{9};
  EXPECT_THROW(deepestOf(g, 1.0f, outside), PreconditionError);
  const std::vector<std::size_t> some{1, 4, 8};
  EXPECT_EQ(deepestOf(g, 1.0f, some), 4u);
}

TEST(Grid, AlgebraPerCell) {
  const GridGeometry geo = makeGeometry(0, 0, 0.5, 3, 2);
  Grid a(geo), b(geo);
  for (int i = 0; i < 6; ++i) {
    a.data()[i] = static_cast<float>(i);
    b.data()[i] = static_cast<float>(5 - i);
  }
  Grid m = a;
  maxInto(m, b);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(m.data()[i], static_cast<float>(std::max(i, 5 - i)));

  Grid l = a;
  std::vector<std::int16_t> labels(6, 0);
  maxIntoLabelled(l, labels, b, 7);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(l.data()[i], static_cast<float>(std::max(i, 5 - i)));
    EXPECT_EQ(labels[i], (5 - i) > i ? 7 : 0) << i;
  }

  Grid p = a;
  multiplyInto(p, b);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(p.data()[i], static_cast<float>(i * (5 - i)));

  Grid s = a;
  addScaledInto(s, b, 0.5f);
  for (int i = 0; i < 6; ++i) EXPECT_FLOAT_EQ(s.data()[i], static_cast<float>(i + 0.5 * (5 - i)));

  Grid k = a;
  Grid mask(geo, 1.0f);
  mask.at(1, 0) = 0.0f;
  mask.at(2, 1) = -3.0f;  // nonzero keeps
  maskInto(k, mask);
  EXPECT_EQ(k.at(1, 0), 0.0f);
  EXPECT_EQ(k.at(2, 1), a.at(2, 1));
  EXPECT_EQ(k.at(0, 1), a.at(0, 1));

  EXPECT_DOUBLE_EQ(sum(a), 15.0);
  EXPECT_DOUBLE_EQ(maxAbsDifference(a, b), 5.0);
  EXPECT_DOUBLE_EQ(maxAbsDifference(a, a), 0.0);
}

TEST(Grid, AlgebraRequiresMatchingGeometry) {
  Grid a(makeGeometry(0, 0, 0.5, 3, 2)), b(makeGeometry(0, 0, 0.5, 2, 3)), c(makeGeometry(0.5, 0, 0.5, 3, 2));
  EXPECT_THROW(maxInto(a, b), PreconditionError);
  EXPECT_THROW(maxInto(a, c), PreconditionError);
  EXPECT_THROW(multiplyInto(a, b), PreconditionError);
  EXPECT_THROW(addScaledInto(a, c, 1.0f), PreconditionError);
  EXPECT_THROW(maskInto(a, b), PreconditionError);
  EXPECT_THROW(maxAbsDifference(a, c), PreconditionError);
  std::vector<std::int16_t> labels(6);
  EXPECT_THROW(maxIntoLabelled(a, labels, b, 1), PreconditionError);
  std::vector<std::int16_t> shortLabels(5);
  Grid d = a;
  EXPECT_THROW(maxIntoLabelled(a, shortLabels, d, 1), PreconditionError);
}

TEST(Grid, MaxAbsDifferenceTreatsNanAndInfinity) {
  const GridGeometry geo = makeGeometry(0, 0, 1, 2, 1);
  Grid a(geo, 0.0f), b(geo, 0.0f);
  a.at(0, 0) = std::numeric_limits<float>::infinity();
  b.at(0, 0) = std::numeric_limits<float>::infinity();
  EXPECT_EQ(maxAbsDifference(a, b), 0.0);
  a.at(1, 0) = std::nanf("");
  EXPECT_TRUE(std::isinf(maxAbsDifference(a, b)));
  b.at(1, 0) = std::nanf("");
  EXPECT_EQ(maxAbsDifference(a, b), 0.0);
}

TEST(GridWindows, WindowedMergesEqualTheWholeOnesWhereTheOtherGridIsZeroOutside) {
  const GridGeometry g = test::makeGeometry(0.0, 0.0, 0.1, 9, 7);
  const CellWindow w{2, 1, 6, 5};
  Grid other(g, 0.0f);
  for (int iy = w.iy0; iy < w.iy1; ++iy)
    for (int ix = w.ix0; ix < w.ix1; ++ix) other.at(ix, iy) = 0.1f * static_cast<float>(ix + iy);
  Grid a(g, 0.3f), b(g, 0.3f);
  std::vector<std::int16_t> la(g.cellCount(), 4), lb(g.cellCount(), 4);
  maxIntoLabelled(a, la, other, 9);
  maxIntoLabelled(b, lb, other, 9, w);
  EXPECT_EQ(maxAbsDifference(a, b), 0.0);
  EXPECT_EQ(la, lb);
  addScaledInto(a, other, 0.7f);
  addScaledInto(b, other, 0.7f, w);
  EXPECT_EQ(maxAbsDifference(a, b), 0.0);
  // Windows clip to the grid, unite, and fill only their cells.
  EXPECT_TRUE((CellWindow{3, 3, 3, 8}).empty());
  const CellWindow u = w.unite(CellWindow{5, 0, 12, 2});
  EXPECT_EQ(u.ix0, 2);
  EXPECT_EQ(u.iy0, 0);
  EXPECT_EQ(u.ix1, 12);
  EXPECT_EQ(u.iy1, 5);
  EXPECT_EQ(w.unite(CellWindow{}).ix1, w.ix1);
  Grid f(g, 1.0f);
  fillWindow(f, u, 0.0f);
  EXPECT_EQ(sum(f), static_cast<double>(g.cellCount() - 7 * 5));  // x 2..8 of the grid, y 0..4
}

}  // namespace
}  // namespace arplace
