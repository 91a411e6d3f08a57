#include "arplace/place/catalog.hpp"

namespace arplace {

const GeneralizedSuccessModel* ModelCatalog::find(const std::string& grasp, Arm arm) const {
  const auto g = models.find(grasp);
  if (g == models.end()) return nullptr;
  const auto a = g->second.find(arm);
  return a == g->second.end() ? nullptr : &a->second;
}

const std::vector<std::string>& ModelCatalog::graspsOf(const std::string& type) const {
  static const std::vector<std::string> kNone;
  const auto it = typeGrasps.find(type);
  return it == typeGrasps.end() ? kNone : it->second;
}

}  // namespace arplace
