#include "arplace/grid/resample.hpp"

#include "arplace/base/error.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace arplace {
namespace {

using test::makeGeometry;

Grid randomGrid(const GridGeometry& g, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.1f, 1.0f);
  Grid out(g);
  for (float& v : out.data()) v = u(rng);
  return out;
}

TEST(Resample, IdentityReproducesTheGrid) {
  const Grid src = randomGrid(makeGeometry(-0.5, 0.25, 0.05, 17, 11), 1);
  Grid dst(src.geometry(), -3.0f);
  resampleInto(src, Pose2{}, dst);
  EXPECT_EQ(maxAbsDifference(src, dst), 0.0);
  dst.fill(-3.0f);
  resampleNearestInto(src, Pose2{}, dst);
  EXPECT_EQ(maxAbsDifference(src, dst), 0.0);
}

TEST(Resample, IdentityIntoALargerAlignedGridEmbedsAndZeroPads) {
  const Grid src = randomGrid(makeGeometry(0.0, 0.0, 0.1, 4, 3), 2);
  Grid dst(makeGeometry(-0.5, -0.3, 0.1, 12, 10), 9.0f);
  resampleInto(src, Pose2{}, dst);
  for (int iy = 0; iy < 10; ++iy)
    for (int ix = 0; ix < 12; ++ix) {
      const int sx = ix - 5, sy = iy - 3;
      const bool inside = sx >= 0 && sx < 4 && sy >= 0 && sy < 3;
      EXPECT_EQ(dst.at(ix, iy), inside ? src.at(sx, sy) : 0.0f) << ix << "," << iy;
    }
}

TEST(Resample, QuarterTurnAboutACellCornerPermutesCellsExactly) {
  const Grid src = randomGrid(makeGeometry(0.0, 0.0, 0.1, 6, 4), 3);
  // D <- S: rotate by +90 degrees, then move by a lattice vector (the pivot is a cell corner).
  const Pose2 dstFromSrc{0.3, 0.2, kPi / 2.0};
  Grid dst(makeGeometry(-0.4, -0.1, 0.1, 10, 12));
  Grid nearest(dst.geometry());
  resampleInto(src, dstFromSrc, dst);
  resampleNearestInto(src, dstFromSrc, nearest);
  int hits = 0;
  for (int iy = 0; iy < dst.height(); ++iy)
    for (int ix = 0; ix < dst.width(); ++ix) {
      const Vector2 ps = dstFromSrc.inverseTransformPoint(dst.geometry().cellCentre(ix, iy));
      const auto cell = src.geometry().cellOf(ps);
      const float expected = cell ? src.at((*cell)(0), (*cell)(1)) : 0.0f;
      EXPECT_EQ(dst.at(ix, iy), expected) << ix << "," << iy;
      EXPECT_EQ(nearest.at(ix, iy), expected) << ix << "," << iy;
      if (cell) ++hits;
    }
  EXPECT_EQ(hits, 24);
  EXPECT_DOUBLE_EQ(sum(dst), sum(src));

  // And back again.
  Grid back(src.geometry());
  resampleInto(dst, dstFromSrc.inverse(), back);
  EXPECT_EQ(maxAbsDifference(back, src), 0.0);
}

TEST(Resample, BilinearIsExactForLinearFieldsInside) {
  const GridGeometry gs = makeGeometry(-1.0, -1.0, 0.1, 20, 20);
  Grid src(gs);
  auto f = [](const Vector2& p) { return 0.3 + 0.2 * p.x() - 0.15 * p.y(); };
  for (int iy = 0; iy < 20; ++iy)
    for (int ix = 0; ix < 20; ++ix) src.at(ix, iy) = static_cast<float>(f(gs.cellCentre(ix, iy)));
  const Pose2 dstFromSrc{2.0, -1.0, 0.7};
  Grid dst(GridGeometry::covering(0.0, -3.0, 4.0, 1.0, 0.037));
  resampleInto(src, dstFromSrc, dst);
  int checked = 0;
  for (int iy = 0; iy < dst.height(); ++iy)
    for (int ix = 0; ix < dst.width(); ++ix) {
      const Vector2 ps = dstFromSrc.inverseTransformPoint(dst.geometry().cellCentre(ix, iy));
      const bool interior = ps.x() > -0.95 && ps.x() < 0.95 && ps.y() > -0.95 && ps.y() < 0.95;
      const bool outside = ps.x() < -1.05 || ps.x() > 1.05 || ps.y() < -1.05 || ps.y() > 1.05;
      if (interior) {
        EXPECT_NEAR(dst.at(ix, iy), f(ps), 1e-5);
        ++checked;
      } else if (outside) {
        EXPECT_EQ(dst.at(ix, iy), 0.0f);
      }
    }
  EXPECT_GT(checked, 2000);
}

TEST(Resample, FadesToZeroOverTheLastHalfCell) {
  const Grid src(makeGeometry(0.0, 0.0, 0.1, 4, 1), 1.0f);
  // dst centres every 0.05 m from x = 0.325, on the centre line y = 0.05 of the source row.
  Grid dst(makeGeometry(0.3, 0.025, 0.05, 6, 1), 7.0f);
  resampleInto(src, Pose2{}, dst);
  // Along y the source is one row: its centre line has full weight.
  EXPECT_FLOAT_EQ(dst.at(0, 0), 1.0f);   // x = 0.325 between centres 0.25 and 0.35
  EXPECT_FLOAT_EQ(dst.at(1, 0), 0.75f);  // 0.375: between the last centre 0.35 and the zero ring at 0.45
  EXPECT_FLOAT_EQ(dst.at(2, 0), 0.25f);  // 0.425
  EXPECT_FLOAT_EQ(dst.at(3, 0), 0.0f);   // 0.475: beyond the ring
  EXPECT_FLOAT_EQ(dst.at(5, 0), 0.0f);
}

TEST(Resample, CellsOutOfReachAreCleared) {
  const Grid src(makeGeometry(0.0, 0.0, 0.1, 3, 3), 1.0f);
  Grid dst(makeGeometry(-5.0, -5.0, 0.1, 100, 100), 4.0f);
  resampleInto(src, Pose2{1.0, 1.0, 0.3}, dst);
  EXPECT_EQ(dst.at(0, 0), 0.0f);
  EXPECT_EQ(dst.at(99, 99), 0.0f);
  EXPECT_GT(sum(dst), 5.0);
  dst.fill(4.0f);
  resampleNearestInto(src, Pose2{1.0, 1.0, 0.3}, dst);
  EXPECT_EQ(dst.at(0, 0), 0.0f);
  EXPECT_NEAR(sum(dst), 9.0, 2.0);
  EXPECT_THROW(resampleInto(src, Pose2{std::nan(""), 0.0, 0.0}, dst), PreconditionError);
  Grid same = src;
  EXPECT_THROW(resampleInto(same, Pose2{}, same), PreconditionError);
}

TEST(Resample, ResolutionChangePreservesMassApproximately) {
  // A smooth bump resampled from 5 cm to 2.5 cm cells keeps its integral.
  const GridGeometry gs = makeGeometry(-1.0, -1.0, 0.05, 40, 40);
  Grid src(gs);
  for (int iy = 0; iy < 40; ++iy)
    for (int ix = 0; ix < 40; ++ix) {
      const Vector2 c = gs.cellCentre(ix, iy);
      src.at(ix, iy) = static_cast<float>(std::exp(-c.squaredNorm() / (2.0 * 0.09)));
    }
  Grid dst(GridGeometry::covering(-1.5, -1.5, 1.5, 1.5, 0.025));
  resampleInto(src, Pose2{0.1, -0.2, 1.0}, dst);
  const double massSrc = sum(src) * 0.05 * 0.05, massDst = sum(dst) * 0.025 * 0.025;
  EXPECT_NEAR(massDst, massSrc, 0.01 * massSrc);
}

// Reference: bilinear interpolation of the zero-padded source at every dst centre, no shortcuts.
double bilinearReference(const Grid& src, const Vector2& p) {
  const GridGeometry& g = src.geometry();
  const double u = (p.x() - g.origin.x()) / g.resolution - 0.5, v = (p.y() - g.origin.y()) / g.resolution - 0.5;
  const double fu = std::floor(u), fv = std::floor(v);
  const int i = static_cast<int>(fu), j = static_cast<int>(fv);
  auto at = [&](int a, int b) -> double {
    return (a < 0 || a >= g.width || b < 0 || b >= g.height) ? 0.0 : src.at(a, b);
  };
  const double fx = u - fu, fy = v - fv;
  return (1 - fx) * (1 - fy) * at(i, j) + fx * (1 - fy) * at(i + 1, j) + (1 - fx) * fy * at(i, j + 1) + fx * fy * at(i + 1, j + 1);
}

TEST(Resample, MatchesAPerCellReferenceForRandomPoses) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Grid src = randomGrid(makeGeometry(u(rng), u(rng), 0.05 + 0.03 * (u(rng) + 1.0), 7 + trial % 9, 5 + trial % 7), 100 + trial);
    const Pose2 pose{u(rng), u(rng), kPi * u(rng)};
    Grid dst(GridGeometry::covering(-2.0, -2.0, 2.0, 2.0, 0.02 + 0.02 * (u(rng) + 1.0)), 5.0f);
    Grid nearest(dst.geometry(), 5.0f);
    resampleInto(src, pose, dst);
    resampleNearestInto(src, pose, nearest);
    for (int iy = 0; iy < dst.height(); ++iy)
      for (int ix = 0; ix < dst.width(); ++ix) {
        const Vector2 ps = pose.inverseTransformPoint(dst.geometry().cellCentre(ix, iy));
        ASSERT_NEAR(dst.at(ix, iy), bilinearReference(src, ps), 1e-5) << trial << ": " << ix << "," << iy;
        const auto cell = src.geometry().cellOf(ps);
        if (cell) {
          ASSERT_EQ(nearest.at(ix, iy), src.at((*cell)(0), (*cell)(1))) << trial;
        } else {
          ASSERT_EQ(nearest.at(ix, iy), 0.0f) << trial;
        }
      }
  }
}

TEST(MirrorGridY, FlipsRowsAndTwiceIsIdentity) {
  const Grid src = randomGrid(makeGeometry(0.2, -0.35, 0.05, 9, 14), 4);
  Grid m, mm;
  mirrorGridY(src, m);
  for (int iy = 0; iy < 14; ++iy)
    for (int ix = 0; ix < 9; ++ix) EXPECT_EQ(m.at(ix, iy), src.at(ix, 13 - iy));
  EXPECT_TRUE(m.geometry() == src.geometry());
  mirrorGridY(m, mm);
  EXPECT_EQ(maxAbsDifference(mm, src), 0.0);
  // The mirror is the reflection y -> -y of the field: the centre (x, y) goes to (x, -y).
  const Vector2 c = src.geometry().cellCentre(3, 2), cm = m.geometry().cellCentre(3, 11);
  EXPECT_NEAR(c.y(), -cm.y(), 1e-12);
  // In place; odd height keeps the middle row.
  Grid odd = randomGrid(makeGeometry(0.0, -0.175, 0.05, 5, 7), 5);
  const Grid copy = odd;
  mirrorGridY(odd, odd);
  for (int iy = 0; iy < 7; ++iy)
    for (int ix = 0; ix < 5; ++ix) EXPECT_EQ(odd.at(ix, iy), copy.at(ix, 6 - iy));
}

TEST(MirrorGridY, RequiresASymmetricLattice) {
  const Grid src(makeGeometry(0.0, -0.3, 0.05, 4, 11));
  Grid out;
  EXPECT_THROW(mirrorGridY(src, out), PreconditionError);
}

TEST(Resample, TheWindowedResampleWritesItsWindowAndEqualsTheWholeOne) {
  // A small source turned and shifted into a larger destination: the window covers every cell
  // the whole resample makes non-zero, the cells outside it keep what they held, and inside it
  // the values are the whole resample's bit for bit.
  const Grid src = randomGrid(makeGeometry(-0.3, -0.2, 0.05, 12, 8), 5);
  const Pose2 frame{1.1, 0.7, 0.4};
  Grid whole(makeGeometry(0.0, 0.0, 0.05, 60, 50), 0.0f);
  resampleInto(src, frame, whole);
  Grid windowed(whole.geometry(), 7.0f);
  const CellWindow w = resampleIntoWindow(src, frame, windowed);
  ASSERT_FALSE(w.empty());
  EXPECT_LT(static_cast<double>((w.ix1 - w.ix0) * (w.iy1 - w.iy0)), 0.3 * 60 * 50);
  for (int iy = 0; iy < 50; ++iy)
    for (int ix = 0; ix < 60; ++ix) {
      const bool inside = ix >= w.ix0 && ix < w.ix1 && iy >= w.iy0 && iy < w.iy1;
      if (inside) {
        EXPECT_EQ(windowed.at(ix, iy), whole.at(ix, iy)) << ix << ", " << iy;
      } else {
        EXPECT_EQ(windowed.at(ix, iy), 7.0f) << ix << ", " << iy;
        EXPECT_EQ(whole.at(ix, iy), 0.0f) << ix << ", " << iy;
      }
    }
}

}  // namespace
}  // namespace arplace
