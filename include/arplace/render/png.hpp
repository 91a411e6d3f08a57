#pragma once
/// @file png.hpp
/// Pictures of grids with the conventions of DESIGN.md §7: top-down, world frame, metres on the
/// axes; probability red (0) - white - green (1); utility red - white - blue; -inf / unreachable
/// black; isobars at 0.2, 0.5, 0.8; tables and obstacles to scale; the robot as a circle of its
/// radius with its uncertainty; objects with their uncertainty; the best cell as a black square.

#include "arplace/grid/grid.hpp"
#include "arplace/place/scene.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace arplace::render {

enum class ColorScale { Probability, Utility };

/// What to draw besides the grid.
struct Overlay {
  const Scene* scene = nullptr;      ///< tables, obstacles, robot, objects (optional)
  double robotRadius = 0.25;         ///< [m]
  std::optional<Vector2> best;       ///< centre of the best cell [m, world]
  std::string title;
  std::vector<std::vector<Vector2>> polygons;  ///< extra outlines, e.g. sampled boundaries [m, world]
  std::vector<float> isobars{0.2f, 0.5f, 0.8f};
};

/// Writes `grid` as a PNG picture (atomically). Values of `ColorScale::Utility` grids are mapped
/// from their min..max; -inf cells are black.
/// @throws arplace::Error naming the path if it cannot be written
void writeGridPng(const Grid& grid, const std::filesystem::path& path, ColorScale scale,
                  const Overlay& overlay = {}, int pixelsPerMetre = 120);

}  // namespace arplace::render
