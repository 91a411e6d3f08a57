#pragma once
// Shared test worlds: analytic models and small scenes built in code (tests/support).
#include "arplace/grid/grid.hpp"
#include "arplace/place/catalog.hpp"
#include "arplace/place/scene.hpp"
#include "support/synthetic.hpp"

#include <cmath>

namespace arplace::test {

/// A grid geometry by its origin (lower-left corner of cell (0, 0)) [m], resolution [m] and size.
inline GridGeometry makeGeometry(double ox, double oy, double r, int w, int h) {
  GridGeometry g;
  g.origin = Vector2(ox, oy);
  g.resolution = r;
  g.width = w;
  g.height = h;
  return g;
}

/// Task weights w_S [s], w_T and w_E (the other task fields at their defaults).
inline TaskWeights taskWeights(double wS, double wT, double wE = 0.0) {
  TaskWeights w;
  w.wSuccess = wS;
  w.wTime = wT;
  w.wEnergy = wE;
  return w;
}

/// The value of the cell holding world point p, 0 outside the grid.
inline double valueAt(const Grid& g, const Vector2& p) {
  const auto c = g.geometry().cellOf(p);
  return c ? g.at((*c)(0), (*c)(1)) : 0.0;
}

/// A 20-vertex ellipse centred at (cx, cy) with semi-axes (a, b), counter-clockwise.
inline Polygon ellipse(double cx, double cy, double a, double b, int n = 20) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    p.emplace_back(cx + a * std::cos(t), cy + b * std::sin(t));
  }
  return p;
}

/// Catalog with the shipped synthetic B21r side and top models for the right arm only (the left arm
/// is mirrored) and the usual types.
inline ModelCatalog syntheticCatalog() {
  ModelCatalog c;
  c.robotRadius = 0.25;
  c.typeGrasps = {{"cup", {"side"}}, {"glass", {"top"}}, {"plate", {"side"}}, {"knife", {"top"}}};
  c.models["side"][Arm::Right] = syntheticB21rModel("side");
  c.models["top"][Arm::Right] = syntheticB21rModel("top");
  return c;
}

/// A kitchen: a 1.2 x 0.8 table at `tablePose`, the robot 2 m away, one cup placed in table
/// coordinates at (tx, ty) with table-frame yaw `tyaw`.
inline Scene kitchen(const Pose2& tablePose, double tx, double ty, double tyaw, double sigmaObj = 0.02,
                     double sigmaRob = 0.03) {
  Scene s;
  s.grid.resolution = 0.05;
  s.samples = {100, 7};
  s.tables.push_back(Table::rectangle("table", tablePose, 1.2, 0.8));
  const Vector2 robotXY = tablePose.transformPoint(Vector2(0.0, -2.0));
  s.robot.pose = Pose2{robotXY.x(), robotXY.y(), tablePose.yaw + kPi / 2};
  s.robot.covariance = Vector3(sigmaRob * sigmaRob, sigmaRob * sigmaRob, 0.0).asDiagonal();
  SceneObject cup;
  cup.name = "cup";
  cup.table = "table";
  cup.position = tablePose.transformPoint(Vector2(tx, ty));
  cup.yaw = normalizeAngle(tablePose.yaw + tyaw);
  cup.covariance = Vector3(sigmaObj * sigmaObj, sigmaObj * sigmaObj, 0.1 * 0.1).asDiagonal();
  cup.types = {{"cup", 1.0}};
  s.objects.push_back(cup);
  s.grid.bounds = std::array<double, 4>{};
  // World bounds: the table grown by 1.5 m, in world axes.
  double xmin = 1e9, ymin = 1e9, xmax = -1e9, ymax = -1e9;
  for (const Vector2& v : s.tables[0].worldOutline()) {
    xmin = std::min(xmin, v.x()); ymin = std::min(ymin, v.y());
    xmax = std::max(xmax, v.x()); ymax = std::max(ymax, v.y());
  }
  s.grid.bounds = std::array<double, 4>{xmin - 1.5, ymin - 1.5, xmax + 1.5, ymax + 1.5};
  return s;
}

}  // namespace arplace::test
