// Plans for two objects (dissertation 7.5.2, Figs. 7.14, 7.15, 7.18) and the transformational rule
// of 5.6.3.3: hand-built worlds with straight drives whose plan times can be added up by hand, the
// dissertation's arithmetic, symmetry under swapping the objects, reversed legs, and the plan choice
// flipping when a chair blocks the two-object place (7.6).
#include "arplace/utility/plans.hpp"

#include "arplace/base/error.hpp"
#include "arplace/pipeline/report.hpp"
#include "arplace/utility/passability.hpp"
#include "support/worlds.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace arplace {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// 6 m x 2 m of free floor at 0.1 m: one straight cell move takes exactly 1 s at 0.1 m/s.
GridGeometry corridor() { return GridGeometry{Vector2(0.0, 0.0), 0.1, 60, 20}; }
Vector2 centre(int ix, int iy) { return corridor().cellCentre(ix, iy); }

GraspPlaceGrid emptyGrasp(const GridGeometry& g = corridor()) {
  GraspPlaceGrid out;
  out.probability = Grid(g, 0.0f);
  out.requiredYaw = Grid(g, kNaN);
  out.arm.assign(g.cellCount(), -1);
  return out;
}

void setCell(GraspPlaceGrid& g, int ix, int iy, float p, double yaw, Arm arm) {
  g.probability.at(ix, iy) = p;
  g.requiredYaw.at(ix, iy) = static_cast<float>(yaw);
  g.arm[g.probability.geometry().linearIndex(ix, iy)] = static_cast<std::int8_t>(arm);
}

// An object graspable from one cell only, with one arm only.
PlanObject singleCellObject(const std::string& name, int ix, int iy, float p, double yaw, Arm arm) {
  PlanObject o;
  o.name = name;
  o.anyArm = emptyGrasp();
  o.arms = {emptyGrasp(), emptyGrasp()};
  setCell(o.anyArm, ix, iy, p, yaw, arm);
  setCell(o.arms[static_cast<std::size_t>(arm)], ix, iy, p, yaw, arm);
  return o;
}

BothPlaceGrid emptyBoth(const GridGeometry& g = corridor()) {
  BothPlaceGrid b;
  b.probability = Grid(g, 0.0f);
  b.requiredYaw = Grid(g, kNaN);
  b.pFirst = Grid(g, 0.0f);
  b.pSecond = Grid(g, 0.0f);
  b.scheme.assign(g.cellCount(), GraspScheme::None);
  return b;
}

BothPlaceGrid singleCellBoth(int ix, int iy, float p12, float p1, float p2, double yaw, GraspScheme scheme) {
  BothPlaceGrid b = emptyBoth();
  b.probability.at(ix, iy) = p12;
  b.requiredYaw.at(ix, iy) = static_cast<float>(yaw);
  b.pFirst.at(ix, iy) = p1;
  b.pSecond.at(ix, iy) = p2;
  b.scheme[corridor().linearIndex(ix, iy)] = scheme;
  return b;
}

// Robot at x = 0.55 and the put-down pose at x = 5.55 on the line y = 1.05, both facing +x.
PlanWorld corridorWorld(double wT = 0.1) {
  PlanWorld w;
  w.blocked = Grid(corridor(), 0.0f);
  w.robot = Pose2{centre(5, 10).x(), centre(5, 10).y(), 0.0};
  w.putDown = Pose2{centre(55, 10).x(), centre(55, 10).y(), 0.0};
  w.task.wSuccess = 30.0;
  w.task.wTime = wT;
  return w;
}

// obj1 at x = 2.55 (right arm, p 0.9), obj2 at x = 3.55 (left arm, p 0.8), both facing +x; the
// two-object place at x = 3.05.
struct Corridor {
  PlanWorld world = corridorWorld();
  PlanObject first = singleCellObject("obj1", 25, 10, 0.9f, 0.0, Arm::Right);
  PlanObject second = singleCellObject("obj2", 35, 10, 0.8f, 0.0, Arm::Left);
  BothPlaceGrid both = singleCellBoth(30, 10, 0.5f, 0.8f, 0.625f, 0.0, GraspScheme::RL);
};

std::vector<double> legs(const PlanEvaluation& e) {
  std::vector<double> out;
  for (const PlanStep& s : e.steps) out.push_back(s.driveSeconds);
  return out;
}

void expectLegs(const PlanEvaluation& e, const std::vector<double>& expected) {
  const std::vector<double> got = legs(e);
  ASSERT_EQ(got.size(), expected.size()) << toString(e.kind);
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-9) << toString(e.kind) << " leg " << i;
}

TEST(Plans, StraightDrivesAddUpByHand) {
  const Corridor c;
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  // A: robot -> obj1 2 m (20 s), -> put-down 3 m, put-down -> obj2 2 m backwards, -> put-down 2 m.
  expectLegs(plans.plan(PlanKind::A), {20, 30, 20, 20});
  // B: robot -> obj2 3 m, -> put-down 2 m, -> obj1 3 m backwards, -> put-down 3 m.
  expectLegs(plans.plan(PlanKind::B), {30, 20, 30, 30});
  // C: robot -> obj1 (right arm) 2 m, -> obj2 (left arm) 1 m, -> put-down 2 m.
  expectLegs(plans.plan(PlanKind::C), {20, 10, 20});
  // D: robot -> obj2 (left arm) 3 m, -> obj1 (right arm) 1 m backwards, -> put-down 3 m.
  expectLegs(plans.plan(PlanKind::D), {30, 10, 30});
  // E: robot -> both 2.5 m, -> put-down 2.5 m.
  expectLegs(plans.plan(PlanKind::E), {25, 25});

  // Manipulation steps as in Fig. 7.15: A/B 4, C/D 3, E 2, 20 s each.
  const double manip[] = {80, 80, 60, 60, 40};
  const double seconds[] = {170, 190, 110, 130, 90};
  // u = (p1 + p2) * 30 - 0.1 * t; E uses each object's factor at the two-object place.
  const double utility[] = {1.7 * 30 - 17, 1.7 * 30 - 19, 1.7 * 30 - 11, 1.7 * 30 - 13, 1.425 * 30 - 9};
  for (int k = 0; k < kPlanCount; ++k) {
    const PlanEvaluation& e = plans.plans[static_cast<std::size_t>(k)];
    EXPECT_TRUE(e.feasible) << toString(e.kind) << ": " << e.note;
    EXPECT_EQ(e.kind, static_cast<PlanKind>(k));
    EXPECT_NEAR(e.manipulationSeconds, manip[k], 1e-12) << toString(e.kind);
    EXPECT_NEAR(e.seconds, seconds[k], 1e-6) << toString(e.kind);
    EXPECT_NEAR(e.seconds, e.driveSeconds + e.manipulationSeconds, 1e-12);
    EXPECT_NEAR(e.utility, utility[k], 1e-5) << toString(e.kind);
  }
  EXPECT_FLOAT_EQ(static_cast<float>(plans.plan(PlanKind::E).p[0]), 0.8f);
  EXPECT_FLOAT_EQ(static_cast<float>(plans.plan(PlanKind::E).p[1]), 0.625f);
  ASSERT_TRUE(plans.best);
  EXPECT_EQ(*plans.best, PlanKind::C);
  // The rule of 5.6.3.3: p12 = 0.5 < 0.85, so the best one-object-at-a-time plan (C).
  EXPECT_FLOAT_EQ(static_cast<float>(plans.twoObjectP), 0.5f);
  EXPECT_EQ(plans.threshold, 0.85);
  ASSERT_TRUE(plans.byThreshold);
  EXPECT_EQ(*plans.byThreshold, PlanKind::C);
}

TEST(Plans, StepsNameTheObjectsArmsPlacesAndPutDownPose) {
  const Corridor c;
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  EXPECT_EQ(plans.objects[0], "obj1");
  EXPECT_EQ(plans.objects[1], "obj2");
  const PlanEvaluation& a = plans.plan(PlanKind::A);
  ASSERT_EQ(a.steps.size(), 4u);
  const PlanStepKind kinds[] = {PlanStepKind::Grasp, PlanStepKind::Put, PlanStepKind::Grasp, PlanStepKind::Put};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(a.steps[static_cast<std::size_t>(i)].kind, kinds[i]);
  EXPECT_EQ(a.steps[0].objects, std::vector<int>{0});
  EXPECT_EQ(a.steps[2].objects, std::vector<int>{1});
  EXPECT_NEAR(a.steps[0].place.x, 2.55, 1e-9);
  EXPECT_NEAR(a.steps[1].place.x, 5.55, 1e-9);  // the put-down pose
  EXPECT_EQ(a.steps[1].ix, -1);
  EXPECT_EQ(a.arm[0], Arm::Right);
  EXPECT_EQ(a.arm[1], Arm::Left);
  // C: the only feasible assignment is obj1 right, obj2 left; D the same arms in the other order.
  const PlanEvaluation& d = plans.plan(PlanKind::D);
  ASSERT_EQ(d.steps.size(), 3u);
  EXPECT_EQ(d.steps[0].objects, std::vector<int>{1});
  EXPECT_EQ(d.steps[0].arms, std::vector<Arm>{Arm::Left});
  EXPECT_EQ(d.steps[1].arms, std::vector<Arm>{Arm::Right});
  EXPECT_EQ(d.steps[2].kind, PlanStepKind::PutBoth);
  EXPECT_EQ(d.steps[2].objects, (std::vector<int>{0, 1}));
  const PlanEvaluation& e = plans.plan(PlanKind::E);
  ASSERT_EQ(e.steps.size(), 2u);
  EXPECT_EQ(e.steps[0].kind, PlanStepKind::GraspBoth);
  EXPECT_EQ(e.steps[0].arms, (std::vector<Arm>{Arm::Right, Arm::Left}));  // RL
  EXPECT_EQ(describePlan(PlanKind::C, "cup", "glass"), "grasp cup | grasp glass with the other arm | put both");
  EXPECT_EQ(describePlan(PlanKind::B, "cup", "glass"), "grasp glass | put glass | grasp cup | put cup");
}

TEST(Plans, TheBetterArmAssignmentIsKeptForOneAfterTheOther) {
  Corridor c;
  // obj1 can be grasped with either arm: right at x = 2.55 (p 0.9), left at x = 1.55 (p 0.7); obj2
  // with either arm at x = 3.55 (right p 0.95, left p 0.8).
  setCell(c.first.arms[static_cast<std::size_t>(Arm::Left)], 15, 10, 0.7f, 0.0, Arm::Left);
  setCell(c.second.arms[static_cast<std::size_t>(Arm::Right)], 35, 10, 0.95f, 0.0, Arm::Right);
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  // C right-then-left: 20 + 10 + 20 s, p 0.9 + 0.8; left-then-right: 10 + 20 + 20 s, p 0.7 + 0.95.
  // Utilities 51 - 11 = 40.0 and 49.5 - 11 = 38.5: the first assignment.
  const PlanEvaluation& pc = plans.plan(PlanKind::C);
  EXPECT_EQ(pc.arm[0], Arm::Right);
  EXPECT_EQ(pc.arm[1], Arm::Left);
  EXPECT_NEAR(pc.utility, 40.0, 1e-5);
  // With obj1's left place better (p 0.85) the other assignment wins: 1.8 * 30 - 11 = 43 > 40.
  setCell(c.first.arms[static_cast<std::size_t>(Arm::Left)], 15, 10, 0.85f, 0.0, Arm::Left);
  const PlanEvaluation pc2 = evaluatePlans(c.world, c.first, c.second, c.both).plan(PlanKind::C);
  EXPECT_EQ(pc2.arm[0], Arm::Left);
  EXPECT_EQ(pc2.arm[1], Arm::Right);
  EXPECT_NEAR(pc2.utility, 1.8 * 30 - 11, 1e-5);
}

TEST(Plans, ImportanceOfTimeMakesGraspingBothAtOnceBestWhileTheThresholdRuleDoesNot) {
  Corridor c;
  c.world.task.wTime = 1.0;
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  // u(C) = 51 - 110 = -59, u(E) = 42.75 - 90 = -47.25.
  EXPECT_NEAR(plans.plan(PlanKind::E).utility, -47.25, 1e-5);
  ASSERT_TRUE(plans.best && plans.byThreshold);
  EXPECT_EQ(*plans.best, PlanKind::E);
  EXPECT_EQ(*plans.byThreshold, PlanKind::C);  // p12 0.5 < 0.85
  // The threshold rule picks E once p12 reaches the threshold, and a lower threshold does too.
  c.world.task.twoObjectThreshold = 0.5;
  EXPECT_EQ(*evaluatePlans(c.world, c.first, c.second, c.both).byThreshold, PlanKind::E);
  c.world.task.twoObjectThreshold = 0.85;
  c.both = singleCellBoth(30, 10, 0.85f, 0.9f, 0.95f, 0.0, GraspScheme::RL);
  EXPECT_EQ(*evaluatePlans(c.world, c.first, c.second, c.both).byThreshold, PlanKind::E);
}

TEST(Plans, ThresholdSelectorOnItsOwn) {
  std::array<PlanEvaluation, kPlanCount> plans;
  for (int k = 0; k < kPlanCount; ++k) plans[static_cast<std::size_t>(k)].kind = static_cast<PlanKind>(k);
  EXPECT_FALSE(selectByThreshold(plans, 0.9, 0.85));  // nothing feasible
  plans[1].feasible = true;
  plans[1].utility = 3.0;
  plans[3].feasible = true;
  plans[3].utility = 5.0;
  plans[4].feasible = true;
  plans[4].utility = -100.0;
  EXPECT_EQ(*selectByThreshold(plans, 0.85, 0.85), PlanKind::E);  // at the threshold: E, whatever its utility
  EXPECT_EQ(*selectByThreshold(plans, 0.849, 0.85), PlanKind::D);
  plans[4].feasible = false;
  EXPECT_EQ(*selectByThreshold(plans, 0.99, 0.85), PlanKind::D);  // E infeasible
}

TEST(Plans, EnergyOfTheLegsAndManipulationsWhenItMatters) {
  Corridor c;
  c.world.task.wEnergy = 0.5;
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  const EnergyModel e;  // 50 J/m, 20 J/rad, 400 J per object grasped or put, 100 W
  // A drives 2 + 3 + 2 + 2 m and handles an object 4 times, without turning.
  const double joulesA = 9.0 * e.joulesPerMetre + 4.0 * e.graspJoules;
  EXPECT_NEAR(plans.plan(PlanKind::A).joules, joulesA, 1e-3);
  EXPECT_NEAR(plans.plan(PlanKind::A).utility, 51.0 - 17.0 - 0.5 * joulesA / e.chargeWatts, 1e-4);
  const double joulesE = 5.0 * e.joulesPerMetre + 4.0 * e.graspJoules;
  EXPECT_NEAR(plans.plan(PlanKind::E).joules, joulesE, 1e-3);
}

TEST(Plans, DissertationArithmeticOfFigures714715And718) {
  TaskWeights w;
  w.wSuccess = 30.0;
  w.wTime = 0.1;
  // Fig. 7.14: t(A) = 56.5 + 40.0 + 35.2 + 35.2 + 4 * 20 = 246.9 s, u(A) = 28.1 s.
  EXPECT_NEAR(56.5 + 40.0 + 35.2 + 35.2 + 4 * w.manipulationSeconds, 246.9, 1e-9);
  EXPECT_NEAR(planUtility(0.900, 0.861, 246.9, kInf, w), 28.1, 0.05);
  // Fig. 7.15 rows (p printed with 3 decimals, t and u with one): A-E.
  struct Row { double p1, p2, t, u; };
  const Row fig715[] = {{0.900, 0.861, 247.0, 28.1}, {0.900, 0.861, 246.6, 28.2}, {0.847, 0.861, 181.0, 33.2},
                        {0.847, 0.861, 192.6, 32.0}, {0.847, 0.718, 133.8, 33.6}};
  // (Row C recomputes to 33.14 s: its printed probabilities are rounded.)
  for (const Row& r : fig715) EXPECT_NEAR(planUtility(r.p1, r.p2, r.t, kInf, w), r.u, 0.07) << r.t;
  // E wins in Fig. 7.15 ...
  EXPECT_GT(planUtility(0.847, 0.718, 133.8, kInf, w), planUtility(0.847, 0.861, 181.0, kInf, w));
  // ... and D after the chair (Fig. 7.18), E dropping to -7.1 s.
  const Row fig718[] = {{0.668, 0.816, 292.6, 15.3}, {0.668, 0.816, 249.0, 19.6}, {0.668, 0.816, 239.0, 20.6},
                        {0.668, 0.816, 227.4, 21.8}, {0.137, 0.125, 150.1, -7.1}};
  for (const Row& r : fig718) EXPECT_NEAR(planUtility(r.p1, r.p2, r.t, kInf, w), r.u, 0.06) << r.t;
  // The transformational rule picks neither E: p12 = 0.847 * 0.718 = 0.61 < 0.85.
  EXPECT_LT(0.847 * 0.718, w.twoObjectThreshold);
  EXPECT_EQ(planUtility(0.9, 0.9, kInf, kInf, w), -kInf);
  w.wEnergy = 1.0;
  EXPECT_NEAR(planUtility(0.5, 0.5, 10.0, 200.0, w, EnergyModel{}), 30.0 - 1.0 - 2.0, 1e-12);
}

TEST(Plans, UnreachablePlacesAreNeverChosen) {
  Corridor c;
  // A better place for obj1 (p 0.99 at x = 1.55) boxed in by blocked cells.
  setCell(c.first.anyArm, 15, 10, 0.99f, 0.0, Arm::Right);
  for (int ix = 13; ix <= 17; ++ix)
    for (int iy = 8; iy <= 12; ++iy)
      if (ix == 13 || ix == 17 || iy == 8 || iy == 12) c.world.blocked.at(ix, iy) = 1.0f;
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  const PlanEvaluation& a = plans.plan(PlanKind::A);
  ASSERT_TRUE(a.feasible);
  EXPECT_EQ(a.steps[0].ix, 25);  // the reachable place
  EXPECT_NEAR(a.p[0], 0.9, 1e-6);
  // The same box around obj1's only place: A, B and C, D (which need it) and nothing else fail.
  Corridor boxed;
  for (int ix = 23; ix <= 27; ++ix)
    for (int iy = 8; iy <= 12; ++iy)
      if (ix == 23 || ix == 27 || iy == 8 || iy == 12) boxed.world.blocked.at(ix, iy) = 1.0f;
  // The corridor is 2 m wide: the box blocks the line y = 1.05 but the robot drives around it.
  const TwoObjectPlans p2 = evaluatePlans(boxed.world, boxed.first, boxed.second, boxed.both);
  for (const PlanKind k : {PlanKind::A, PlanKind::B, PlanKind::C, PlanKind::D}) {
    EXPECT_FALSE(p2.plan(k).feasible) << toString(k);
    EXPECT_EQ(p2.plan(k).utility, -kInf);
    EXPECT_FALSE(p2.plan(k).note.empty());
  }
  EXPECT_TRUE(p2.plan(PlanKind::E).feasible);
  ASSERT_TRUE(p2.best);
  EXPECT_EQ(*p2.best, PlanKind::E);
  EXPECT_EQ(*p2.byThreshold, PlanKind::E);  // no one-at-a-time plan is left
  EXPECT_GT(p2.plan(PlanKind::E).driveSeconds, 50.0);  // around the box
}

TEST(Plans, OneArmTasksHaveNoOneAfterTheOtherOrBothAtOncePlans) {
  Corridor c;
  c.world.task.arms = {Arm::Right};
  c.both = emptyBoth();  // combineTwoObjects gives 0 everywhere with one arm
  c.second = singleCellObject("obj2", 35, 10, 0.8f, 0.0, Arm::Right);
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  EXPECT_TRUE(plans.plan(PlanKind::A).feasible);
  EXPECT_TRUE(plans.plan(PlanKind::B).feasible);
  EXPECT_FALSE(plans.plan(PlanKind::C).feasible);
  EXPECT_NE(plans.plan(PlanKind::C).note.find("both arms"), std::string::npos);
  EXPECT_FALSE(plans.plan(PlanKind::E).feasible);
  EXPECT_EQ(plans.twoObjectP, 0.0);
  EXPECT_EQ(*plans.best, PlanKind::A);
}

TEST(Plans, LegsToThePutDownPoseEqualForwardDrivesWithAsymmetricSpeedsAndObstacles) {
  Corridor c;
  c.world.motion.forwardSpeed = 0.1;
  c.world.motion.backwardSpeed = 0.04;
  c.world.motion.turnLeftSpeed = 6.0 * kPi / 180.0;
  c.world.motion.turnRightSpeed = 2.5 * kPi / 180.0;
  // A wall across most of the corridor between the places and the put-down pose.
  for (int iy = 0; iy < 16; ++iy) c.world.blocked.at(45, iy) = 1.0f;
  c.world.putDown.yaw = 2.0;
  // Places facing different ways.
  c.first = singleCellObject("obj1", 25, 10, 0.9f, kPi / 2, Arm::Right);
  c.second = singleCellObject("obj2", 35, 4, 0.8f, -3.0 * kPi / 4, Arm::Left);
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  int checked = 0;
  for (const PlanEvaluation& e : plans.plans) {
    ASSERT_TRUE(e.feasible) << toString(e.kind) << ": " << e.note;
    for (std::size_t i = 1; i < e.steps.size(); ++i) {
      const PlanStep& s = e.steps[i];
      if (s.kind != PlanStepKind::Put && s.kind != PlanStepKind::PutBoth) continue;
      const Pose2 from = e.steps[i - 1].place;
      const TravelTimeField f = computeTravelTime(c.world.blocked, from, c.world.motion);
      EXPECT_NEAR(s.driveSeconds, f.costTo(c.world.putDown.translation(), c.world.putDown.yaw).seconds, 1e-9)
          << toString(e.kind) << " step " << i;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 7);
}

TEST(Plans, SwappingTheObjectsSwapsAWithBAndCWithD) {
  // Two cups on one table edge (the synthetic B21r models), an obstacle, the put-down pose aside.
  const ModelCatalog catalog = test::syntheticCatalog();
  Scene s = test::kitchen(Pose2{3.0, 2.0, 0.0}, 0.1, -0.2, kPi / 2 - 2.0 * kPi / 3.0);
  s.objects[0].name = "a";
  SceneObject b = s.objects[0];
  b.name = "b";
  b.position = Vector2(2.85, 1.8);
  b.yaw = normalizeAngle(kPi / 2 + 2.0 * kPi / 3.0);
  s.objects.push_back(b);
  s.obstacles.push_back({"bin", Pose2{1.6, 1.0, 0.3}, 0.3, 0.3, std::nullopt});
  s.robot.pose = Pose2{4.6, 0.6, kPi};
  s.putDown = Pose2{1.2, 3.4, kPi / 2};
  s.task.wTime = 0.1;
  const GridGeometry world = sceneGridGeometry(s);
  AnswerOptions o;
  o.diagnose = false;
  o.plans = true;
  const QueryAnswer ab = answerQuery(s, catalog, {"a", "b"}, world, o);
  const QueryAnswer ba = answerQuery(s, catalog, {"b", "a"}, world, o);
  ASSERT_TRUE(ab.report.plans && ba.report.plans);
  const TwoObjectPlans& x = *ab.report.plans;
  const TwoObjectPlans& y = *ba.report.plans;
  const std::pair<PlanKind, PlanKind> pairs[] = {{PlanKind::A, PlanKind::B}, {PlanKind::B, PlanKind::A},
                                                 {PlanKind::C, PlanKind::D}, {PlanKind::D, PlanKind::C},
                                                 {PlanKind::E, PlanKind::E}};
  for (const auto& [k, l] : pairs) {
    const PlanEvaluation& u = x.plan(k);
    const PlanEvaluation& v = y.plan(l);
    ASSERT_EQ(u.feasible, v.feasible) << toString(k);
    if (!u.feasible) continue;
    EXPECT_EQ(u.seconds, v.seconds) << toString(k);
    EXPECT_EQ(u.utility, v.utility) << toString(k);
    EXPECT_EQ(u.p[0], v.p[1]) << toString(k);
    EXPECT_EQ(u.p[1], v.p[0]) << toString(k);
    EXPECT_EQ(u.arm[0], v.arm[1]) << toString(k);
    ASSERT_EQ(u.steps.size(), v.steps.size());
    for (std::size_t i = 0; i < u.steps.size(); ++i) {
      EXPECT_EQ(u.steps[i].place.x, v.steps[i].place.x);
      EXPECT_EQ(u.steps[i].place.y, v.steps[i].place.y);
    }
  }
  EXPECT_TRUE(x.plan(PlanKind::A).feasible);
  EXPECT_EQ(x.twoObjectP, y.twoObjectP);
}

// Two glasses (top grasps) near the south-east corner of a table, the robot south of it, the
// put-down pose west of it. The weights make grasping both at once the best plan; a chair on the
// two-object place then makes a one-object-at-a-time plan best (dissertation 7.6, Fig. 7.18).
Scene glassesAtACorner() {
  Scene s;
  s.grid.resolution = 0.05;
  s.grid.bounds = std::array<double, 4>{0.5, -0.2, 5.5, 4.0};
  s.samples = {60, 3};
  s.tables.push_back(Table::rectangle("table", Pose2{3.0, 2.0, 0.0}, 1.2, 0.8));
  s.robot.pose = Pose2{3.6, 0.3, kPi / 2};
  s.robot.covariance = Vector3(0.0009, 0.0009, 0.0).asDiagonal();
  for (const auto& [name, x] : {std::pair<std::string, double>{"g1", 3.45}, {"g2", 3.25}}) {
    SceneObject o;
    o.name = name;
    o.table = "table";
    o.position = Vector2(x, 1.78);
    o.covariance = Vector3(0.0004, 0.0004, 0.0).asDiagonal();
    o.types = {{"glass", 1.0}};
    s.objects.push_back(o);
  }
  s.putDown = Pose2{1.0, 2.0, kPi};
  s.task.wSuccess = 30.0;
  s.task.wTime = 0.1;
  return s;
}

TEST(Plans, AChairOnTheTwoObjectPlaceFlipsThePlanToOneAtATime) {
  const ModelCatalog catalog = test::syntheticCatalog();
  Scene s = glassesAtACorner();
  AnswerOptions o;
  o.diagnose = false;
  o.plans = true;
  const GridGeometry world = sceneGridGeometry(s);
  const QueryAnswer before = answerQuery(s, catalog, {"g1", "g2"}, world, o);
  ASSERT_TRUE(before.report.plans);
  const TwoObjectPlans& p = *before.report.plans;
  ASSERT_TRUE(p.best);
  EXPECT_EQ(*p.best, PlanKind::E);
  // Both glasses are top grasps close together: E's place serves both almost as well as their own
  // places, and saves a manipulation (20 s) and the drives between places.
  EXPECT_GT(p.plan(PlanKind::E).p[0], 0.9);
  EXPECT_GT(p.plan(PlanKind::E).p[1], 0.9);
  EXPECT_LT(p.plan(PlanKind::E).seconds, p.plan(PlanKind::C).seconds);
  // E grasps from the query's own two-object place (the same grid, travel time and weights).
  const PlanStep& both = p.plan(PlanKind::E).steps[0];
  EXPECT_EQ(both.ix, before.report.byUtility.ix);
  EXPECT_EQ(both.iy, before.report.byUtility.iy);
  EXPECT_EQ(p.twoObjectP, before.report.best.p);
  EXPECT_EQ(both.utility, *before.report.utility);
  EXPECT_EQ(static_cast<float>(both.driveSeconds), static_cast<float>(before.report.byUtility.seconds));
  const Pose2 place = p.plan(PlanKind::E).steps[0].place;
  // The chair stands exactly on that place.
  s.obstacles.push_back({"chair", Pose2{place.x, place.y, 0.0}, 0.45, 0.45, Matrix2::Identity() * 0.0004});
  const QueryAnswer after = answerQuery(s, catalog, {"g1", "g2"}, world, o);
  const TwoObjectPlans& q = *after.report.plans;
  ASSERT_TRUE(q.best);
  EXPECT_NE(*q.best, PlanKind::E);
  EXPECT_TRUE(q.plan(*q.best).feasible);
  EXPECT_LT(q.plan(PlanKind::E).p[0] * q.plan(PlanKind::E).p[1], 0.1);  // the chair stands on the place
  EXPECT_LT(q.plan(PlanKind::E).utility, p.plan(PlanKind::E).utility);
  EXPECT_NE(*q.byThreshold, PlanKind::E);
}

TEST(Plans, MissingPutDownPoseIsInvalidInput) {
  const ModelCatalog catalog = test::syntheticCatalog();
  Scene s = glassesAtACorner();
  s.putDown.reset();
  AnswerOptions o;
  o.diagnose = false;
  o.plans = true;
  try {
    answerQuery(s, catalog, {"g1", "g2"}, sceneGridGeometry(s), o);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("put_down"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makePlanWorld(s, sceneGridGeometry(s), 0.25), InvalidInput);
  // Plans need two objects.
  s.putDown = Pose2{1.0, 2.0, kPi};
  EXPECT_THROW(answerQuery(s, catalog, {"g1"}, sceneGridGeometry(s), o), InvalidInput);
}

TEST(Plans, APutDownPoseInsideAnObstacleMakesEveryPlanInfeasibleWithANote) {
  Corridor c;
  for (int ix = 53; ix <= 57; ++ix)
    for (int iy = 8; iy <= 12; ++iy) c.world.blocked.at(ix, iy) = 1.0f;
  const TwoObjectPlans plans = evaluatePlans(c.world, c.first, c.second, c.both);
  for (const PlanEvaluation& e : plans.plans) {
    EXPECT_FALSE(e.feasible) << toString(e.kind);
    EXPECT_NE(e.note.find("put-down pose lies inside"), std::string::npos) << e.note;
  }
  EXPECT_FALSE(plans.best);
  EXPECT_FALSE(plans.byThreshold);
}

TEST(Plans, BadSettingsAndPosesAreInvalidInput) {
  Corridor c;
  c.world.task.manipulationSeconds = -1.0;
  EXPECT_THROW(evaluatePlans(c.world, c.first, c.second, c.both), InvalidInput);
  c.world.task.manipulationSeconds = 20.0;
  c.world.task.twoObjectThreshold = 1.5;
  EXPECT_THROW(evaluatePlans(c.world, c.first, c.second, c.both), InvalidInput);
  c.world.task.twoObjectThreshold = 0.85;
  c.world.putDown = Pose2{9.0, 1.0, 0.0};  // outside the grid
  EXPECT_THROW(evaluatePlans(c.world, c.first, c.second, c.both), InvalidInput);
  c.world.putDown = Pose2{5.55, 1.05, 0.0};
  c.world.robot = Pose2{-1.0, 1.0, 0.0};
  EXPECT_THROW(evaluatePlans(c.world, c.first, c.second, c.both), InvalidInput);
  c.world.robot = Pose2{0.55, 1.05, 0.0};
  c.world.motion.forwardSpeed = 0.0;
  EXPECT_THROW(evaluatePlans(c.world, c.first, c.second, c.both), InvalidInput);
  c.world.motion.forwardSpeed = 0.1;
  Corridor other;
  other.both = emptyBoth(GridGeometry{Vector2(0.0, 0.0), 0.1, 10, 10});
  EXPECT_THROW(evaluatePlans(other.world, other.first, other.second, other.both), PreconditionError);
}

TEST(Plans, ReusingTheRobotsSearchGivesTheSameAnswer) {
  const Corridor c;
  const TwoObjectPlans a = evaluatePlans(c.world, c.first, c.second, c.both);
  TravelTimeSearch robot;
  robot.start(c.world.blocked, c.world.robot, c.world.motion);
  const TwoObjectPlans b = evaluatePlans(c.world, c.first, c.second, c.both, &robot);
  EXPECT_EQ(a.dijkstraRuns, b.dijkstraRuns + 1);
  EXPECT_LE(a.dijkstraRuns, 7);
  // The states of the given robot search are not counted as the evaluation's.
  EXPECT_LT(b.statesSettled, a.statesSettled);
  // A robot search driven to completion before gives the same answer as well.
  TravelTimeSearch complete;
  complete.start(c.world.blocked, c.world.robot, c.world.motion);
  complete.complete();
  const TwoObjectPlans d = evaluatePlans(c.world, c.first, c.second, c.both, &complete);
  for (int k = 0; k < kPlanCount; ++k)
    EXPECT_EQ(a.plans[static_cast<std::size_t>(k)].utility, d.plans[static_cast<std::size_t>(k)].utility);
  for (int k = 0; k < kPlanCount; ++k) {
    EXPECT_EQ(a.plans[static_cast<std::size_t>(k)].utility, b.plans[static_cast<std::size_t>(k)].utility);
    EXPECT_EQ(a.plans[static_cast<std::size_t>(k)].seconds, b.plans[static_cast<std::size_t>(k)].seconds);
  }
}

}  // namespace
}  // namespace arplace
