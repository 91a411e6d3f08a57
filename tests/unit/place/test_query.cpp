// The ARPlace of one object in the world: all edges, both arms, type beliefs (4.2, 5.3, 5.4, 5.7).
#include "arplace/place/query.hpp"

#include "arplace/base/error.hpp"
#include "arplace/grid/contour.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace arplace {
namespace {

using test::kitchen;
using test::syntheticCatalog;

struct Answer {
  ObjectArplace arplace;
  BestPlace best;
};

Answer solve(const Scene& scene, const ModelCatalog& catalog) {
  Answer a{computeObjectArplace(scene, catalog, scene.objects.front(), sceneGridGeometry(scene)), {}};
  a.best = bestPlace(a.arplace);
  return a;
}

// Bilinear-free lookup: the value of the cell containing p.
using test::valueAt;

TEST(ObjectArplace, BestPlaceFacesTheNearEdgeWithTheRightArmForAHandleToTheRight) {
  const ModelCatalog catalog = syntheticCatalog();
  const Pose2 tablePose{3.1, 1.7, 0.0};
  const Answer a = solve(kitchen(tablePose, 0.0, -0.2, 0.0), catalog);  // 0.2 m from edge 0
  ASSERT_TRUE(a.best.found);
  EXPECT_GT(a.best.p, 0.5);
  EXPECT_EQ(a.best.source.edge, 0);
  EXPECT_EQ(a.best.source.arm, Arm::Right);
  EXPECT_NEAR(a.best.yaw, kPi / 2, 1e-9);  // facing +y, into the table across edge 0
  // The robot stands in front of the edge, outside the table and not closer than its radius.
  const Vector2 inTable = tablePose.inverseTransformPoint(Vector2(a.best.x, a.best.y));
  EXPECT_LT(inTable.y(), -0.4 - 0.24);
  EXPECT_GT(inTable.y(), -0.4 - 1.0);
  for (float p : a.arplace.probability.data()) {
    EXPECT_GE(p, 0.0f);
    EXPECT_LE(p, 1.0f);
  }
}

TEST(ObjectArplace, MovingTheObjectAlongTheEdgeMovesTheArgmaxByTheSameDistance) {
  // 4.3.2: the ARPlace keeps its position relative to the object along the edge.
  const ModelCatalog catalog = syntheticCatalog();
  const Pose2 tablePose{3.0, 2.0, 0.0};
  const Answer a = solve(kitchen(tablePose, -0.2, -0.2, 0.0), catalog);
  for (const double d : {0.05, 0.15, 0.3}) {
    const Answer b = solve(kitchen(tablePose, -0.2 + d, -0.2, 0.0), catalog);
    ASSERT_TRUE(b.best.found);
    EXPECT_NEAR(b.best.x - a.best.x, d, 0.05 + 1e-9) << "d " << d;
    EXPECT_NEAR(b.best.y, a.best.y, 1e-9) << "d " << d;
    EXPECT_NEAR(b.best.p, a.best.p, 1e-5) << "d " << d;
  }
}

TEST(ObjectArplace, MovingAndTurningTheTableLeavesTheGridUnchangedInTableCoordinates) {
  const ModelCatalog catalog = syntheticCatalog();
  const Pose2 poseA{3.0, 2.0, 0.0}, poseB{-1.3, 4.2, 0.9};
  const Answer a = solve(kitchen(poseA, 0.1, -0.2, 0.0), catalog);
  const Answer b = solve(kitchen(poseB, 0.1, -0.2, 0.0), catalog);
  EXPECT_NEAR(a.best.p, b.best.p, 0.05);  // both are resampled from the same RFS grid
  // Compare on A's cells, looked up in B at the same table coordinates.
  double sumAbs = 0.0;
  int n = 0;
  const Grid& ga = a.arplace.probability;
  for (int iy = 0; iy < ga.height(); ++iy)
    for (int ix = 0; ix < ga.width(); ++ix) {
      const Vector2 t = poseA.inverseTransformPoint(ga.geometry().cellCentre(ix, iy));
      const double vb = valueAt(b.arplace.probability, poseB.transformPoint(t));
      sumAbs += std::abs(ga.at(ix, iy) - vb);
      ++n;
    }
  // Nearest-cell lookup in a rotated lattice differs by up to one cell: small on average.
  EXPECT_LT(sumAbs / n, 0.01);
  const Vector2 ta = poseA.inverseTransformPoint(Vector2(a.best.x, a.best.y));
  const Vector2 tb = poseB.inverseTransformPoint(Vector2(b.best.x, b.best.y));
  EXPECT_LT((ta - tb).norm(), 0.1);
}

TEST(ObjectArplace, HandleToTheLeftIsGraspedWithTheLeftArmByMirroring) {
  // 5.4 / Fig. 5.6-5.7: the right arm cannot take a handle pointing left; the mirrored model can.
  ModelCatalog catalog = syntheticCatalog();
  Scene scene = kitchen(Pose2{3.0, 2.0, 0.0}, 0.0, -0.2, kPi);  // handle to the robot's left at edge 0
  scene.task.arms = {Arm::Right};
  const Answer rightOnly = solve(scene, catalog);
  scene.task.arms = {Arm::Right, Arm::Left};
  const Answer both = solve(scene, catalog);
  ASSERT_TRUE(both.best.found);
  EXPECT_EQ(both.best.source.arm, Arm::Left);
  EXPECT_EQ(both.best.source.edge, 0);
  EXPECT_GT(both.best.p, rightOnly.best.found ? rightOnly.best.p + 0.3 : 0.3);
}

TEST(ObjectArplace, TheMergeIsTheMaxOverEdgesAndArms) {
  ModelCatalog catalog = syntheticCatalog();
  Scene scene = kitchen(Pose2{3.0, 2.0, 0.4}, 0.45, -0.25, 0.3);  // near a corner: two edges reach it
  QueryOptions options;
  options.keepLayers = true;
  const ObjectArplace a = computeObjectArplace(scene, catalog, scene.objects.front(), sceneGridGeometry(scene), options);
  int edgeLayers = 0;
  for (const Layer& l : a.layers) {
    if (l.name.rfind("type_", 0) == 0) continue;
    ++edgeLayers;
    for (std::size_t i = 0; i < l.grid.data().size(); ++i) ASSERT_LE(l.grid.data()[i], a.probability.data()[i] + 1e-6);
  }
  EXPECT_GE(edgeLayers, 2);
  // Every cell equals one of the layers (max, not sum).
  for (std::size_t i = 0; i < a.probability.data().size(); i += 7) {
    const float p = a.probability.data()[i];
    if (p == 0.0f) continue;
    bool matched = false;
    for (const Layer& l : a.layers)
      if (l.name.rfind("type_", 0) != 0 && std::abs(l.grid.data()[i] - p) < 1e-6) matched = true;
    EXPECT_TRUE(matched) << "cell " << i;
  }
}

TEST(ObjectArplace, TypeBeliefsWeighTheArplacesOfTheTypes) {
  // 5.7, eq. 5.5: p = sum_i p_i A_i.
  const ModelCatalog catalog = syntheticCatalog();
  Scene cupScene = kitchen(Pose2{3.0, 2.0, 0.0}, 0.0, -0.2, 0.0);
  Scene glassScene = cupScene, mixed = cupScene;
  glassScene.objects[0].types = {{"glass", 1.0}};
  mixed.objects[0].types = {{"cup", 0.3}, {"glass", 0.7}};
  const Answer cup = solve(cupScene, catalog), glass = solve(glassScene, catalog), mix = solve(mixed, catalog);
  const auto& pc = cup.arplace.probability.data();
  const auto& pg = glass.arplace.probability.data();
  const auto& pm = mix.arplace.probability.data();
  for (std::size_t i = 0; i < pm.size(); ++i) ASSERT_NEAR(pm[i], 0.3f * pc[i] + 0.7f * pg[i], 1e-5);
}

TEST(ObjectArplace, UnknownTypeOrTableIsAnErrorNamingTheField) {
  const ModelCatalog catalog = syntheticCatalog();
  Scene scene = kitchen(Pose2{3.0, 2.0, 0.0}, 0.0, -0.2, 0.0);
  scene.objects[0].types = {{"teapot", 1.0}};
  try {
    solve(scene, catalog);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("teapot"), std::string::npos) << e.what();
  }
  scene.objects[0].types = {{"cup", 1.0}};
  scene.objects[0].table = "counter";
  EXPECT_THROW(solve(scene, catalog), InvalidInput);
}

TEST(ObjectArplace, ArmGridsSplitTheArplaceByArmAndFacingDirection) {
  // One type: the max over the arm grids is the ARPlace, and each arm grid comes from its own arm
  // and from edges facing its direction.
  const ModelCatalog catalog = syntheticCatalog();
  Scene scene = kitchen(Pose2{3.0, 2.0, 0.4}, 0.45, -0.25, 0.3);
  QueryOptions options;
  options.keepArmGrids = true;
  const ObjectArplace a = computeObjectArplace(scene, catalog, scene.objects.front(), sceneGridGeometry(scene), options);
  // At most 2 arms x 4 directions; near a corner at least two directions for each arm.
  ASSERT_LE(a.armGrids.size(), 8u);
  ASSERT_GE(a.armGrids.size(), 2u);
  Grid mx(a.probability.geometry(), 0.0f);
  for (const ArmDirectionGrid& g : a.armGrids) {
    maxInto(mx, g.probability);
    for (std::size_t i = 0; i < g.label.size(); ++i) {
      if (g.probability.data()[i] <= 0.0f) continue;
      ASSERT_GE(g.label[i], 0);
      const ArplaceSource& s = a.sources[static_cast<std::size_t>(g.label[i])];
      ASSERT_EQ(s.arm, g.arm);
      ASSERT_NEAR(std::remainder(s.yaw - g.yaw, 2 * kPi), 0.0, 1e-6);
    }
  }
  EXPECT_LT(maxAbsDifference(mx, a.probability), 1e-6);
  // Without the option there are none, and the ARPlace is the same.
  const ObjectArplace b = computeObjectArplace(scene, catalog, scene.objects.front(), sceneGridGeometry(scene));
  EXPECT_TRUE(b.armGrids.empty());
  EXPECT_EQ(maxAbsDifference(a.probability, b.probability), 0.0);
}

void expectSameArplace(const ObjectArplace& a, const ObjectArplace& b) {
  EXPECT_EQ(maxAbsDifference(a.probability, b.probability), 0.0);
  EXPECT_EQ(a.label, b.label);
  ASSERT_EQ(a.armGrids.size(), b.armGrids.size());
  for (std::size_t k = 0; k < a.armGrids.size(); ++k) {
    EXPECT_EQ(a.armGrids[k].arm, b.armGrids[k].arm);
    EXPECT_EQ(a.armGrids[k].yaw, b.armGrids[k].yaw);
    EXPECT_EQ(maxAbsDifference(a.armGrids[k].probability, b.armGrids[k].probability), 0.0);
    EXPECT_EQ(a.armGrids[k].label, b.armGrids[k].label);
  }
  EXPECT_EQ(a.sources.size(), b.sources.size());
  EXPECT_EQ(a.edgesComputed, b.edgesComputed);
}

TEST(ObjectArplace, TheSupportHoldsEveryCellAboveZeroAndReusedGridsGiveTheSameArplace) {
  const ModelCatalog catalog = syntheticCatalog();
  Scene scene = kitchen(Pose2{3.0, 2.0, 0.4}, 0.45, -0.25, 0.3);
  const GridGeometry world = sceneGridGeometry(scene);
  QueryOptions options;
  options.keepArmGrids = true;
  ObjectArplace reused;
  computeObjectArplaceInto(scene, catalog, scene.objects.front(), world, options, reused);
  ASSERT_TRUE(reused.support.has_value());
  const CellWindow w = *reused.support;
  EXPECT_FALSE(w.empty());
  EXPECT_LT(static_cast<std::size_t>((w.ix1 - w.ix0) * (w.iy1 - w.iy0)), world.cellCount());
  const auto inside = [&](std::size_t i) {
    const int ix = static_cast<int>(i % static_cast<std::size_t>(world.width));
    const int iy = static_cast<int>(i / static_cast<std::size_t>(world.width));
    return ix >= w.ix0 && ix < w.ix1 && iy >= w.iy0 && iy < w.iy1;
  };
  for (std::size_t i = 0; i < world.cellCount(); ++i) {
    bool positive = reused.probability.data()[i] > 0.0f;
    for (const ArmDirectionGrid& g : reused.armGrids) positive = positive || g.probability.data()[i] > 0.0f;
    ASSERT_TRUE(!positive || inside(i)) << i;
  }
  // Another object (fewer directions near an edge's middle), then one whose type is unknown (it
  // throws half-way), then the first again: each equals a fresh computation.
  Scene other = kitchen(Pose2{3.0, 2.0, 0.4}, 0.0, -0.3, 0.0);
  computeObjectArplaceInto(other, catalog, other.objects.front(), world, options, reused);
  expectSameArplace(reused, computeObjectArplace(other, catalog, other.objects.front(), world, options));
  Scene bad = other;
  bad.objects[0].types = {{"cup", 0.5}, {"teapot", 0.5}};
  EXPECT_THROW(computeObjectArplaceInto(bad, catalog, bad.objects.front(), world, options, reused), InvalidInput);
  computeObjectArplaceInto(scene, catalog, scene.objects.front(), world, options, reused);
  expectSameArplace(reused, computeObjectArplace(scene, catalog, scene.objects.front(), world, options));
}

TEST(ObjectArplace, BestPlaceOfARefinedGridKeepsItsSource) {
  const ModelCatalog catalog = syntheticCatalog();
  const Scene scene = kitchen(Pose2{3.0, 2.0, 0.0}, 0.0, -0.2, 0.0);
  const ObjectArplace a = computeObjectArplace(scene, catalog, scene.objects.front(), sceneGridGeometry(scene));
  Grid refined = a.probability;
  const BestPlace plain = bestPlace(a);
  // Knock out the best cell: the refined best is another cell, with that cell's source.
  refined.at(refined.geometry().cellOf({plain.x, plain.y}).value()(0), refined.geometry().cellOf({plain.x, plain.y}).value()(1)) = 0.0f;
  const BestPlace b = bestPlace(refined, a);
  ASSERT_TRUE(b.found);
  EXPECT_FALSE(b.x == plain.x && b.y == plain.y);
  EXPECT_LE(b.p, plain.p);
  EXPECT_EQ(b.source.edge, 0);
  EXPECT_THROW(bestPlace(Grid(GridGeometry::covering(0, 0, 1, 1, 0.05)), a), PreconditionError);
}

TEST(ObjectArplace, AnObjectFarFromEveryEdgeHasNoPlace) {
  ModelCatalog catalog = syntheticCatalog();
  Scene scene = kitchen(Pose2{3.0, 2.0, 0.0}, 0.0, 0.0, 0.0);
  scene.tables[0] = Table::rectangle("table", Pose2{3.0, 2.0, 0.0}, 3.0, 3.0);  // 1.5 m from every edge
  const Answer a = solve(scene, catalog);
  EXPECT_FALSE(a.best.found);
  EXPECT_EQ(sum(a.arplace.probability), 0.0);
}

}  // namespace
}  // namespace arplace
