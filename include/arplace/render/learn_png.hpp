#pragma once
/// @file learn_png.hpp
/// Pictures of the learning report (dissertation Figs. 3.13-3.15), in the relative feature space:
/// dx_rob to the right, dy_rob up, metres on the axes, the table edge (dx = 0) as a brown line.
/// Successes are green squares, failures red circles, unreachable (not executed) white circles,
/// as in Fig. 3.8. Independent of the learner's types, so the render library needs no libsvm.

#include "arplace/experience/experience.hpp"
#include "arplace/geometry/polygon.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace arplace::render {

/// One object pose: its experience and its classification boundary.
struct PosePanel {
  double objDx = 0.0;             ///< [m]
  double objDpsi = 0.0;           ///< [rad]
  std::vector<Vector2> bases;     ///< [m, RFS]
  std::vector<Outcome> outcomes;  ///< one per base
  Polygon boundary;               ///< SVM boundary (empty: none)
  Polygon landmarks;              ///< landmarks on it (may be empty)
};

/// Fig. 3.13: one panel per pose, columns by dx_obj (ascending), rows by dpsi_obj (ascending, top
/// to bottom); all panels share the same extent. PNG bytes.
/// @throws PreconditionError for no panels; arplace::Error if Cairo fails
std::string renderBoundariesPng(const std::vector<PosePanel>& panels, const std::string& title);

/// Fig. 3.14: all aligned boundaries (2L numbers each as polygons of L landmarks) overlaid, landmark
/// k of every boundary in the k-th colour of a hue wheel, the mean in blue with landmarks 1, 5, 10,
/// 15, 20 numbered. PNG bytes. @throws PreconditionError for no boundaries
std::string renderAlignedPng(const std::vector<Polygon>& aligned, const Polygon& mean, const std::string& title);

/// One deformation mode for Fig. 3.15: the boundaries mean + b * mode for b from the smallest to the
/// largest training weight.
struct ModeVariation {
  std::string label;               ///< e.g. "mode 1 (81.4%)"
  std::vector<Polygon> variations;
};

/// Fig. 3.15: one panel per mode: the training boundaries dashed green, the mean blue, the
/// variations solid bright green. PNG bytes. @throws PreconditionError for no modes
std::string renderModesPng(const std::vector<Polygon>& boundaries, const Polygon& mean,
                           const std::vector<ModeVariation>& modes, const std::string& title);

/// Writes PNG bytes atomically. @throws arplace::Error naming the path
void writePngBytes(const std::string& png, const std::filesystem::path& path);

}  // namespace arplace::render
