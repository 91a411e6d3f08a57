// Algorithm 2 for one edge, in the edge's relative feature space (dissertation 4.2.2).
#include "arplace/place/edge_arplace.hpp"

#include "arplace/base/random.hpp"
#include "arplace/grid/contour.hpp"
#include "arplace/grid/resample.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace arplace {
namespace {

using test::ellipse;

EdgeProblem problemFor(const GeneralizedSuccessModel& model, double dx, double dpsi, double sigmaObj,
                       double sigmaYaw, double sigmaRob, double resolution = 0.05) {
  EdgeProblem p;
  p.model = &model;
  p.object.dx = dx;
  p.object.dpsi = dpsi;
  p.object.covariance = Vector3(sigmaObj * sigmaObj, sigmaObj * sigmaObj, sigmaYaw * sigmaYaw).asDiagonal();
  p.robot.covariance = Matrix2::Identity() * sigmaRob * sigmaRob;
  p.samples = 100;
  p.seed = 11;
  p.resolution = resolution;
  return p;
}

using test::valueAt;

TEST(EdgeArplace, WithoutUncertaintyTheArplaceIsTheBooleanBoundary) {
  // 4.2.2.1: with ground truth the ARPlace is 1 inside the reconstructed boundary, 0 outside.
  const Polygon square{{-0.8, -0.3}, {-0.4, -0.3}, {-0.4, 0.1}, {-0.8, 0.1}};
  const GeneralizedSuccessModel model = constantBoundaryModel(square, 0.0, 0.7, true);
  EdgeArplace engine;
  const Grid& g = engine.compute(problemFor(model, 0.2, -kPi / 2, 0.0, 0.0, 0.0));
  ASSERT_GT(g.width(), 0);
  int inside = 0;
  for (int iy = 0; iy < g.height(); ++iy)
    for (int ix = 0; ix < g.width(); ++ix) {
      const Vector2 c = g.geometry().cellCentre(ix, iy);
      const bool in = containsPoint(square, c);
      EXPECT_FLOAT_EQ(g.at(ix, iy), in ? 1.0f : 0.0f) << c.transpose();
      inside += in;
    }
  EXPECT_EQ(inside, 8 * 8);  // 0.4 m x 0.4 m at 5 cm
  EXPECT_EQ(engine.validBoundaryCount(), 100);
}

TEST(EdgeArplace, TheGridCoversTheKernelsReachAndIsSymmetricAboutTheXAxis) {
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  EdgeArplace engine;
  const Grid& g = engine.compute(problemFor(model, 0.2, -kPi / 2, 0.02, 0.3, 0.05));
  ASSERT_GT(g.width(), 0);
  EXPECT_NEAR(g.geometry().origin.y(), -0.5 * g.height() * g.geometry().resolution, 1e-9);
  // Every border cell is (numerically) zero: nothing was cut off.
  for (int ix = 0; ix < g.width(); ++ix) {
    EXPECT_LT(g.at(ix, 0), 1e-4);
    EXPECT_LT(g.at(ix, g.height() - 1), 1e-4);
  }
  for (int iy = 0; iy < g.height(); ++iy) {
    EXPECT_LT(g.at(0, iy), 1e-4);
    EXPECT_LT(g.at(g.width() - 1, iy), 1e-4);
  }
}

TEST(EdgeArplace, OutsideTheDomainThereIsNoPlace) {
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  EdgeArplace engine;
  // 2 m into the table: far outside the domain of any sample.
  const Grid& g = engine.compute(problemFor(model, 2.0, -kPi / 2, 0.02, 0.1, 0.03));
  EXPECT_EQ(engine.validBoundaryCount(), 0);
  EXPECT_EQ(g.geometry().cellCount(), 0u);
}

TEST(EdgeArplace, SameSeedSameGridOtherSeedOtherGrid) {
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  EdgeProblem p = problemFor(model, 0.2, -kPi / 2, 0.03, 0.3, 0.03);
  EdgeArplace a, b;
  const Grid ga = a.compute(p);
  const Grid gb = b.compute(p);
  ASSERT_EQ(ga.geometry(), gb.geometry());
  EXPECT_EQ(maxAbsDifference(ga, gb), 0.0);
  p.seed = 12;
  const Grid gc = b.compute(p);
  EXPECT_TRUE(!(gc.geometry() == ga.geometry()) || maxAbsDifference(ga, gc) > 0.0);
}

TEST(EdgeArplace, MirroredObjectWithTheLeftArmGivesTheMirroredGrid) {
  // 5.4: the left-arm ARPlace of an object at dpsi is the mirror image of the right-arm ARPlace of
  // the object at -dpsi, exactly, because both solve the same mirrored problem with the same draws.
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  EdgeProblem right = problemFor(model, 0.25, -kPi / 2 - 0.3, 0.03, 0.2, 0.04);
  right.object.covariance(0, 1) = right.object.covariance(1, 0) = 0.0003;  // correlations mirror too
  right.robot.covariance(0, 1) = right.robot.covariance(1, 0) = 0.0004;
  EdgeProblem left = right;
  left.mirror = true;
  left.object.dpsi = -right.object.dpsi;
  left.object.covariance(0, 1) = left.object.covariance(1, 0) = -0.0003;
  left.robot.covariance(0, 1) = left.robot.covariance(1, 0) = -0.0004;
  EdgeArplace a, b;
  const Grid gr = a.compute(right);
  const Grid gl = b.compute(left);
  Grid mirrored;
  mirrorGridY(gr, mirrored);
  ASSERT_EQ(mirrored.geometry(), gl.geometry());
  EXPECT_LT(maxAbsDifference(mirrored, gl), 1e-6);
  // And it is not trivially symmetric: the right-arm grid differs from its own mirror image.
  EXPECT_GT(maxAbsDifference(mirrored, gr), 0.1);
}

struct Summary {
  double pStar;
  double area;  // of p > 0.001 [m^2]
};

Summary summarize(const Grid& g) {
  return {g.geometry().cellCount() ? argmax(g).value : 0.0, areaAbove(g, 0.001f)};
}

TEST(EdgeArplace, MoreObjectUncertaintyNeverRaisesPStarAndWidensTheArea) {
  // 4.3.4: seeded, 400 samples; Monte-Carlo noise of p* is about 1/sqrt(400) = 0.05 at worst, we
  // allow 0.03 since the samples of neighbouring sigmas share their normal draws.
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  Summary previous{2.0, 0.0};
  for (const double sigma : {0.0, 0.02, 0.05, 0.10, 0.15}) {
    EdgeProblem p = problemFor(model, 0.2, -kPi / 2, sigma, 0.1, 0.03);
    p.samples = 400;
    EdgeArplace engine;
    const Summary s = summarize(engine.compute(p));
    EXPECT_LE(s.pStar, previous.pStar + 0.03) << "sigma_obj " << sigma;
    EXPECT_GE(s.area, previous.area - 1e-9) << "sigma_obj " << sigma;
    previous = s;
  }
  EXPECT_LT(previous.pStar, 0.8);
}

TEST(EdgeArplace, MoreRobotUncertaintyNeverRaisesPStarAndWidensTheArea) {
  // 4.3.5: conditioning is an average, so p* cannot grow; the kernel spreads the support.
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  Summary previous{2.0, 0.0};
  for (const double sigma : {0.0, 0.02, 0.05, 0.10, 0.20}) {
    EdgeArplace engine;
    const Summary s = summarize(engine.compute(problemFor(model, 0.2, -kPi / 2, 0.02, 0.1, sigma)));
    EXPECT_LE(s.pStar, previous.pStar + 1e-6) << "sigma_rob " << sigma;
    EXPECT_GE(s.area, previous.area - 1e-9) << "sigma_rob " << sigma;
    previous = s;
  }
}

TEST(EdgeArplace, AnUncertainEdgeLowersPStar) {
  // The table's pose covariance reaches the object's pose relative to the edge: p* falls as the
  // edge's sigma grows (4.3.4 for the object's own sigma), more slowly than for the object's own
  // sigma since the place moves with the edge: only the object's distance to the edge is
  // uncertain (at 0.2 m from it, an edge sigma of 0.2 m puts the object off the table in 16 % of
  // the samples). Seeded, 400 samples; the tolerance 0.03 as for the object's sigma.
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  Summary previous{2.0, 0.0};
  double first = 0.0;
  for (const double sigma : {0.0, 0.05, 0.10, 0.20}) {
    EdgeProblem p = problemFor(model, 0.2, -kPi / 2, 0.01, 0.05, 0.02);
    p.samples = 400;
    p.edgeCovariance = Matrix2::Identity() * sigma * sigma;
    EdgeArplace engine;
    const Summary s = summarize(engine.compute(p));
    if (sigma == 0.0) first = s.pStar;
    EXPECT_LE(s.pStar, previous.pStar + 0.03) << "sigma_edge " << sigma;
    previous = s;
  }
  EXPECT_LT(previous.pStar, first - 0.1) << "p* " << first << " -> " << previous.pStar;
  // Without edge uncertainty the grid is bit for bit what it was without the field.
  EdgeProblem a = problemFor(model, 0.2, -kPi / 2, 0.02, 0.1, 0.03);
  EdgeProblem b = a;
  b.edgeCovariance = Matrix2::Zero();
  b.robotYawVariance = 0.0;
  EdgeArplace ea, eb;
  EXPECT_EQ(maxAbsDifference(ea.compute(a), eb.compute(b)), 0.0);
}

TEST(EdgeArplace, TheBasesYawUncertaintyLowersPStarAndTurnsTheBoundariesAboutTheObject) {
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  double previous = 2.0, first = 0.0;
  for (const double sigma : {0.0, 0.05, 0.15, 0.3}) {
    EdgeProblem p = problemFor(model, 0.2, -kPi / 2, 0.01, 0.05, 0.02);
    p.samples = 400;
    p.robotYawVariance = sigma * sigma;
    EdgeArplace engine;
    const double pStar = summarize(engine.compute(p)).pStar;
    if (sigma == 0.0) first = pStar;
    EXPECT_LE(pStar, previous + 0.03) << "sigma_yaw " << sigma;
    previous = pStar;
  }
  EXPECT_LT(previous, first - 0.1);
  // One sample, no other uncertainty: the boundary is the straight one turned by the drawn error
  // about the object at (dx, 0).
  EdgeProblem straight = problemFor(model, 0.2, -kPi / 2, 0.0, 0.0, 0.0);
  straight.samples = 1;
  EdgeProblem turned = straight;
  turned.robotYawVariance = 0.01;
  EdgeArplace es, et;
  es.compute(straight);
  et.compute(turned);
  const Polygon& b0 = es.boundaries()[0];
  const Polygon& b1 = et.boundaries()[0];
  ASSERT_FALSE(b1.empty());
  // The engine draws the error from its second stream (seed ^ 0x6a09e667f3bcc909, white box).
  Random extra(straight.seed ^ 0x6a09e667f3bcc909ULL);
  const double e = 0.1 * extra.normal();
  Polygon expected;
  ReconstructionWorkspace ws;
  ASSERT_TRUE(model.reconstruct(0.2, -kPi / 2 - e, expected, ws));
  ASSERT_EQ(b1.size(), expected.size());
  const Vector2 object(0.2, 0.0);
  for (std::size_t i = 0; i < b1.size(); ++i) {
    const Vector2 d = expected[i] - object;
    const Vector2 want = object + Vector2(std::cos(e) * d.x() - std::sin(e) * d.y(), std::sin(e) * d.x() + std::cos(e) * d.y());
    EXPECT_NEAR((b1[i] - want).norm(), 0.0, 1e-12) << i;
  }
  EXPECT_GT(std::abs(e), 1e-3);
  EXPECT_NE(b0.size(), 0u);
}

TEST(EdgeArplace, ParticlesDrawnFromTheGaussianReproduceTheGaussianConditioning) {
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  const double sigma = 0.05;
  EdgeProblem gaussian = problemFor(model, 0.2, -kPi / 2, 0.02, 0.1, sigma);
  EdgeProblem particles = gaussian;
  particles.robot.covariance.setZero();
  Random rng(3);
  for (int i = 0; i < 20000; ++i) {
    particles.robot.particleOffsets.emplace_back(sigma * rng.normal(), sigma * rng.normal());
    particles.robot.particleWeights.push_back(1.0);
  }
  EdgeArplace a, b;
  const Grid ga = a.compute(gaussian);
  const Grid gp = b.compute(particles);
  // Compare on the cells of the Gaussian grid (the particle kernel's reach may differ).
  double worst = 0.0;
  for (int iy = 0; iy < ga.height(); ++iy)
    for (int ix = 0; ix < ga.width(); ++ix) {
      const Vector2 c = ga.geometry().cellCentre(ix, iy);
      worst = std::max(worst, std::abs(ga.at(ix, iy) - valueAt(gp, c)));
    }
  // Particle noise per kernel cell is about sqrt(w/N); summed over the boundary it stays below 0.03.
  EXPECT_LT(worst, 0.03);
}

TEST(EdgeArplace, TopGraspIgnoresTheObjectsYaw) {
  const GeneralizedSuccessModel model = syntheticB21rModel("top");
  EdgeArplace a, b;
  const Grid g1 = a.compute(problemFor(model, 0.2, -kPi / 2, 0.02, 0.3, 0.03));
  const Grid g2 = b.compute(problemFor(model, 0.2, 1.0, 0.02, 0.3, 0.03));
  ASSERT_EQ(g1.geometry(), g2.geometry());
  EXPECT_EQ(maxAbsDifference(g1, g2), 0.0);
}

TEST(EdgeArplace, UnknownYawSpreadsTheSideGraspArplace) {
  // A yaw of null is uniform over (-pi, pi]: for a side grasp most orientations have no boundary.
  const GeneralizedSuccessModel model = syntheticB21rModel("side");
  EdgeProblem known = problemFor(model, 0.2, -kPi / 2, 0.02, 0.1, 0.03);
  EdgeProblem unknown = known;
  unknown.object.yawKnown = false;
  unknown.samples = 400;
  EdgeArplace a, b;
  const double pKnown = argmax(a.compute(known)).value;
  const double pUnknown = argmax(b.compute(unknown)).value;
  EXPECT_GT(pKnown, 0.8);
  EXPECT_LT(pUnknown, 0.7);
  EXPECT_GT(pUnknown, 0.0);
}

TEST(EdgeArplace, TheSyntheticModelsBoundariesTakeTheSimplicityFastPath) {
  // The online cost rests on it (geometry/polygon.hpp): every boundary the shipped synthetic models
  // reconstruct for a spread of object poses is clearly star-shaped, so isSimplePolygon is O(n).
  for (const char* grasp : {"side", "top"}) {
    const GeneralizedSuccessModel model = syntheticB21rModel(grasp);
    for (const bool yawKnown : {true, false}) {
      EdgeProblem p = problemFor(model, 0.2, -kPi / 2, 0.05, 0.6, 0.03);
      p.object.yawKnown = yawKnown;
      p.samples = 300;
      EdgeArplace engine;
      engine.compute(p);
      ASSERT_GT(engine.validBoundaryCount(), 50) << grasp;
      for (const Polygon& b : engine.boundaries()) EXPECT_TRUE(isClearlyStarShaped(b)) << grasp;
    }
  }
}

}  // namespace
}  // namespace arplace
