#include "arplace/place/two_objects.hpp"

#include "arplace/base/error.hpp"

#include <cmath>

namespace arplace {
namespace {

bool sameDirection(double a, double b) { return std::abs(normalizeAngle(a - b)) <= 1e-6; }

const ArmDirectionGrid* findArmGrid(const ObjectArplace& a, Arm arm, double yaw) {
  for (const ArmDirectionGrid& g : a.armGrids)
    if (g.arm == arm && sameDirection(g.yaw, yaw)) return &g;
  return nullptr;
}

}  // namespace

std::string_view toString(GraspScheme scheme) {
  switch (scheme) {
    case GraspScheme::RL: return "RL";
    case GraspScheme::LR: return "LR";
    case GraspScheme::None: break;
  }
  return "";
}

TwoObjectArplace combineTwoObjects(const ObjectArplace& first, const ObjectArplace& second) {
  const GridGeometry& geo = first.probability.geometry();
  ARPLACE_REQUIRE(geo == second.probability.geometry(), "both ARPlaces must be on the same cells");
  ARPLACE_REQUIRE(!first.armGrids.empty() || first.sources.empty(), "first ARPlace lacks its arm grids (keepArmGrids)");
  ARPLACE_REQUIRE(!second.armGrids.empty() || second.sources.empty(), "second ARPlace lacks its arm grids (keepArmGrids)");
  TwoObjectArplace out;
  out.probability.reset(geo, 0.0f);
  out.rl.reset(geo, 0.0f);
  out.lr.reset(geo, 0.0f);
  const std::size_t n = geo.cellCount();
  out.scheme.assign(n, GraspScheme::None);
  out.yaw.assign(n, 0.0);
  out.first.assign(n, -1);
  out.second.assign(n, -1);
  // p1 * p2 > 0 only where both objects' ARPlaces are (ObjectArplace::support).
  const CellWindow both = first.window().intersect(second.window());
  for (const ArmDirectionGrid& g1 : first.armGrids) {
    // Eq. 5.4: the other object with the other arm, facing the same way.
    const Arm other = g1.arm == Arm::Right ? Arm::Left : Arm::Right;
    const ArmDirectionGrid* g2 = findArmGrid(second, other, g1.yaw);
    if (g2 == nullptr) continue;
    const GraspScheme scheme = g1.arm == Arm::Right ? GraspScheme::RL : GraspScheme::LR;
    Grid& perScheme = scheme == GraspScheme::RL ? out.rl : out.lr;
    const std::span<const float> p1 = g1.probability.data(), p2 = g2->probability.data();
    const std::span<float> s = perScheme.data(), p = out.probability.data();
    forEachCellIn(geo, both, [&](std::size_t i) {
      const float v = p1[i] * p2[i];
      if (v <= 0.0f) return;
      if (v > s[i]) s[i] = v;
      if (v > p[i]) {
        p[i] = v;
        out.scheme[i] = scheme;
        out.yaw[i] = g1.yaw;
        out.first[i] = g1.label[i];
        out.second[i] = g2->label[i];
      }
    });
  }
  return out;
}

TwoObjectBest bestTwoObjectPlace(const Grid& probability, const TwoObjectArplace& two, const ObjectArplace& first,
                                 const ObjectArplace& second) {
  ARPLACE_REQUIRE(probability.geometry() == two.probability.geometry(), "grid must be on the two-object ARPlace's cells");
  const CellValue cell = argmaxDeepest(probability);
  if (!cell.valid()) return {};
  return twoObjectPlaceAt(probability, two, first, second, probability.geometry().linearIndex(cell.ix, cell.iy));
}

TwoObjectBest twoObjectPlaceAt(const Grid& probability, const TwoObjectArplace& two, const ObjectArplace& first,
                               const ObjectArplace& second, std::size_t i) {
  const GridGeometry& geo = probability.geometry();
  ARPLACE_REQUIRE(geo == two.probability.geometry(), "grid must be on the two-object ARPlace's cells");
  ARPLACE_REQUIRE(i < geo.cellCount(), "cell inside the grid");
  TwoObjectBest best;
  const float p = probability.data()[i];
  if (!(p > 0.0f) || two.scheme[i] == GraspScheme::None) return best;
  const Vector2 c = geo.cellCentre(static_cast<int>(i % static_cast<std::size_t>(geo.width)),
                                   static_cast<int>(i / static_cast<std::size_t>(geo.width)));
  best.found = true;
  best.x = c.x();
  best.y = c.y();
  best.p = p;
  best.scheme = two.scheme[i];
  best.yaw = two.yaw[i];
  if (two.first[i] >= 0) best.first = first.sources[static_cast<std::size_t>(two.first[i])];
  if (two.second[i] >= 0) best.second = second.sources[static_cast<std::size_t>(two.second[i])];
  const Arm arm1 = best.scheme == GraspScheme::RL ? Arm::Right : Arm::Left;
  const Arm arm2 = arm1 == Arm::Right ? Arm::Left : Arm::Right;
  if (const ArmDirectionGrid* g = findArmGrid(first, arm1, best.yaw)) best.pFirst = g->probability.data()[i];
  if (const ArmDirectionGrid* g = findArmGrid(second, arm2, best.yaw)) best.pSecond = g->probability.data()[i];
  return best;
}

}  // namespace arplace
