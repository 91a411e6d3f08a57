#include "arplace/geometry/pose.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace arplace {
namespace {

void expectPoseNear(const Pose2& a, const Pose2& b, double tol = 1e-12) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(normalizeAngle(a.yaw - b.yaw), 0.0, tol);
}

Pose2 randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> pos(-5.0, 5.0), ang(-kPi, kPi);
  return Pose2{pos(rng), pos(rng), ang(rng)};
}

TEST(NormalizeAngle, RangeIsHalfOpenMinusPiToPi) {
  EXPECT_DOUBLE_EQ(normalizeAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(normalizeAngle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(normalizeAngle(3.0 * kPi), kPi);
  EXPECT_DOUBLE_EQ(normalizeAngle(-3.0 * kPi), kPi);
  EXPECT_DOUBLE_EQ(normalizeAngle(0.0), 0.0);
  EXPECT_NEAR(normalizeAngle(2.0 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(normalizeAngle(kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(normalizeAngle(-kPi - 0.1), kPi - 0.1, 1e-12);
  EXPECT_NEAR(normalizeAngle(7.0), 7.0 - 2.0 * kPi, 1e-12);
  EXPECT_NEAR(normalizeAngle(-100.0), -100.0 + 32.0 * kPi, 1e-12);
}

TEST(NormalizeAngle, AlwaysInRangeAndEquivalent) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(-1000.0, 1000.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = any(rng);
    const double n = normalizeAngle(a);
    ASSERT_GT(n, -kPi);
    ASSERT_LE(n, kPi);
    ASSERT_NEAR(std::sin(n), std::sin(a), 1e-9);
    ASSERT_NEAR(std::cos(n), std::cos(a), 1e-9);
  }
}

TEST(NormalizeAngle, NonFiniteStaysNonFinite) {
  EXPECT_TRUE(std::isnan(normalizeAngle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_FALSE(std::isfinite(normalizeAngle(std::numeric_limits<double>::infinity())));
}

TEST(Pose2, AxesAndRotation) {
  const Pose2 p{1.0, 2.0, kPi / 2.0};
  EXPECT_NEAR(p.xAxis().x(), 0.0, 1e-15);
  EXPECT_NEAR(p.xAxis().y(), 1.0, 1e-15);
  EXPECT_NEAR(p.yAxis().x(), -1.0, 1e-15);
  EXPECT_NEAR(p.yAxis().y(), 0.0, 1e-15);
  EXPECT_TRUE(p.rotation().col(0).isApprox(p.xAxis()));
  EXPECT_TRUE(p.rotation().col(1).isApprox(p.yAxis()));
  const Vector2 q = p.transformPoint({1.0, 0.0});
  EXPECT_NEAR(q.x(), 1.0, 1e-15);
  EXPECT_NEAR(q.y(), 3.0, 1e-15);
  const Vector2 back = p.inverseTransformPoint(q);
  EXPECT_NEAR(back.x(), 1.0, 1e-15);
  EXPECT_NEAR(back.y(), 0.0, 1e-15);
}

TEST(Pose2, ComposeKnownValue) {
  const Pose2 a{1.0, 0.0, kPi / 2.0};
  const Pose2 b{2.0, 0.0, kPi / 2.0};
  const Pose2 c = a.compose(b);
  EXPECT_NEAR(c.x, 1.0, 1e-12);
  EXPECT_NEAR(c.y, 2.0, 1e-12);
  EXPECT_NEAR(c.yaw, kPi, 1e-12);
  EXPECT_LE(c.yaw, kPi);
}

TEST(Pose2, GroupIdentities) {
  std::mt19937 rng(42);
  const Pose2 identity{};
  for (int i = 0; i < 200; ++i) {
    const Pose2 a = randomPose(rng), b = randomPose(rng), c = randomPose(rng);
    expectPoseNear(a.compose(a.inverse()), identity);
    expectPoseNear(a.inverse().compose(a), identity);
    expectPoseNear(a.compose(identity), a);
    expectPoseNear(identity.compose(a), a);
    expectPoseNear(a.compose(b).compose(c), a.compose(b.compose(c)), 1e-11);
    expectPoseNear(a.compose(a.between(b)), b, 1e-11);
    expectPoseNear(a.between(b), b.between(a).inverse(), 1e-11);
    expectPoseNear(a.inverse().inverse(), a);
    const Vector2 p{0.3 * i - 20.0, 1.5};
    EXPECT_TRUE(a.compose(b).transformPoint(p).isApprox(a.transformPoint(b.transformPoint(p)), 1e-12));
    EXPECT_TRUE(a.inverseTransformPoint(a.transformPoint(p)).isApprox(p, 1e-12));
    const Pose2 ab = a.compose(b);
    EXPECT_GT(ab.yaw, -kPi);
    EXPECT_LE(ab.yaw, kPi);
  }
}

TEST(Pose2, IsFinite) {
  EXPECT_TRUE((Pose2{1.0, 2.0, 3.0}).isFinite());
  EXPECT_FALSE((Pose2{std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}).isFinite());
  EXPECT_FALSE((Pose2{0.0, std::numeric_limits<double>::infinity(), 0.0}).isFinite());
  EXPECT_FALSE((Pose2{0.0, 0.0, -std::numeric_limits<double>::infinity()}).isFinite());
}

}  // namespace
}  // namespace arplace
