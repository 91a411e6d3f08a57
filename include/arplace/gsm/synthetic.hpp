#pragma once
/// @file synthetic.hpp
/// Analytic Generalized Success Models: boundaries of known shape written in the real model format,
/// for tests and for the demo until learned models exist. They are not learned from experience.

#include "arplace/gsm/model.hpp"

namespace arplace {

/// A model whose boundary is the same convex polygon for every feature value in a box domain
/// (no modes). With zero uncertainty its ARPlace is exactly that polygon (dissertation 4.2.2.1).
GeneralizedSuccessModel constantBoundaryModel(const Polygon& boundary, double dxMin, double dxMax,
                                              bool usesYaw, const std::string& grasp = "side");

/// A model whose boundary is a fixed polygon translated by (ax * dx_obj + bx, ...): two exact
/// translation modes, linear regression. The boundary for dx_obj is `shape` + (slopeX * dx_obj,
/// slopeY * dx_obj + yawY * sin(dpsi_obj))... see the implementation for the exact family.
struct TranslatingModelSpec {
  Polygon shape;         ///< boundary at dx_obj = 0, dpsi = 0 [m, RFS], CCW, 20 vertices
  double slopeX = -1.0;  ///< boundary moves by slopeX * dx_obj along dx
  double dxMin = 0.0, dxMax = 0.7;
  bool usesYaw = true;
  std::string grasp = "side";
};
GeneralizedSuccessModel translatingModel(const TranslatingModelSpec& spec);

/// The shipped synthetic B21r-like models: "side" (cup handle grasp, depends on dx_obj and
/// dpsi_obj) and "top" (depends on dx_obj only), right arm. Their boundaries follow the shapes of
/// the dissertation's Figs. 4.7, 4.13 and 5.2 qualitatively: a region 0.25 m or more from the edge
/// (the base would bump into the table closer than its radius), shifting with the object, for the
/// side grasp displaced along the edge by the handle direction and empty where the handle faces
/// away. Built by sampling an analytic family over the domain and fitting the PDM and regression
/// of pdm.hpp, like a learned model.
GeneralizedSuccessModel syntheticB21rModel(const std::string& grasp);

}  // namespace arplace
