#include "arplace/geometry/pose.hpp"

#include <cmath>

namespace arplace {

double normalizeAngle(double angle) {
  double a = std::remainder(angle, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Vector2 Pose2::xAxis() const { return {std::cos(yaw), std::sin(yaw)}; }
Vector2 Pose2::yAxis() const { return {-std::sin(yaw), std::cos(yaw)}; }

Matrix2 Pose2::rotation() const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Matrix2 r;
  r << c, -s, s, c;
  return r;
}

Pose2 Pose2::compose(const Pose2& other) const {
  const Vector2 t = transformPoint(other.translation());
  return {t.x(), t.y(), normalizeAngle(yaw + other.yaw)};
}

Pose2 Pose2::inverse() const {
  const Vector2 t = -(rotation().transpose() * translation());
  return {t.x(), t.y(), normalizeAngle(-yaw)};
}

Pose2 Pose2::between(const Pose2& other) const { return inverse().compose(other); }

Vector2 Pose2::transformPoint(const Vector2& p) const { return rotation() * p + translation(); }

Vector2 Pose2::inverseTransformPoint(const Vector2& p) const {
  return rotation().transpose() * (p - translation());
}

bool Pose2::isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw); }

}  // namespace arplace
